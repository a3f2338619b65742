// The state equation x' = F x + D f + G u of App. B.4.1: see simcar/model/linear.hpp.
#include "simcar/model/linear.hpp"

namespace simcar::model {

ConnectionSlopes linear_slopes(const Model& m) {
  const VehicleParams& vp = m.vehicle;
  const wheelrail::Law& law = m.law;
  ConnectionSlopes s;
  for (int t = 0; t < 2; ++t) {
    const int lat = truck_connection(t, c_lateral);
    s.stiffness(lat, lat) = vp.lateral_stiffness;
    s.damping(lat, lat) = vp.lateral_damping;
    for (Connection c : {c_vertical_right, c_vertical_left}) {
      const int k = truck_connection(t, c);
      s.stiffness(k, k) = 0.5 * vp.vertical_stiffness;
      s.damping(k, k) = 0.5 * vp.snubber_slope;
    }
    const int roll = truck_connection(t, c_roll), yaw = truck_connection(t, c_yaw), tram = truck_connection(t, c_tram);
    s.stiffness(roll, roll) = vp.roll_contact_stiffness;
    s.damping(yaw, yaw) = vp.centerplate_friction_moment / vp.centerplate_free_rate;
    s.stiffness(tram, tram) = vp.tram_stiffness;
  }
  const double v = m.speed, b = law.half_contact;
  for (int i = 0; i < 4; ++i) {
    const int y = axle_lateral_connection(i), psi = axle_yaw_connection(i);
    s.damping(y, y) = 2.0 * law.f22 / v;
    s.stiffness(y, psi) = -2.0 * law.f22;
    s.stiffness(psi, y) = 2.0 * b * law.f11 * law.alpha_over_r0;
    s.damping(psi, psi) = 2.0 * b * b * law.f11 / v;
  }
  return s;
}

Linearization linearize(const Model& m) {
  const ConnectionSlopes s = linear_slopes(m);
  const ConnectionMatrix& C = m.geometry;
  const Coords inv_mass = m.mass.cwiseInverse();
  // M q'' = (-C^T K C + E) q - C^T B C q' - C^T (K P + B P_rate) u + H u - C^T f_nl
  const Eigen::Matrix<double, kDof, kDof> stiffness =
      -C.transpose() * s.stiffness * C + Eigen::Matrix<double, kDof, kDof>(m.external_stiffness.asDiagonal());
  const Eigen::Matrix<double, kDof, kDof> damping = -C.transpose() * s.damping * C;
  const CoordInputMatrix input =
      -C.transpose() * (s.stiffness * m.input_position + s.damping * m.input_rate) + m.external_input;
  const Eigen::Matrix<double, kDof, kConnections> force = -C.transpose();
  Linearization lin;
  lin.F.setZero();
  lin.D.setZero();
  lin.G.setZero();
  for (int k = 0; k < kDof; ++k) {
    lin.F(2 * k, 2 * k + 1) = 1.0;
    for (int j = 0; j < kDof; ++j) {
      lin.F(2 * k + 1, 2 * j) = inv_mass[k] * stiffness(k, j);
      lin.F(2 * k + 1, 2 * j + 1) = inv_mass[k] * damping(k, j);
    }
    lin.G.row(2 * k + 1) = inv_mass[k] * input.row(k);
    lin.D.row(2 * k + 1) = inv_mass[k] * force.row(k);
  }
  return lin;
}

ConnectionVector nonlinear_part(const ConnectionSlopes& s, const Data& d) {
  return d.force - s.stiffness * d.local - s.damping * d.local_rate;
}

}  // namespace simcar::model
