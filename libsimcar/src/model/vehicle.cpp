// The assembly of the vehicle (App. B.2, B.3): see simcar/model/vehicle.hpp.
#include "simcar/model/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "simcar/core/error.hpp"

namespace simcar::model {

namespace {
template <class Matrix, std::size_t N>
void extract_rows(const Matrix& dense, std::array<SparseRow, N>& rows) {
  for (int r = 0; r < dense.rows(); ++r) {
    SparseRow& row = rows[static_cast<std::size_t>(r)];
    row.size = 0;
    for (int c = 0; c < dense.cols(); ++c) {
      if (dense(r, c) == 0.0) continue;
      if (row.size == static_cast<int>(row.terms.size())) throw std::logic_error("model: a row has too many terms");
      row.terms[static_cast<std::size_t>(row.size++)] = {c, dense(r, c)};
    }
  }
}
}  // namespace

Model make_model(const VehicleParams& vp, const WheelRailParams& wp, double speed_in_s, double semi_clearance_in,
                 std::optional<contact::ProfileLaw> profile_law) {
  require_in_range("speed_in_s", speed_in_s, 1.0, 3000.0, "in/s");
  require_in_range("semi_clearance_in", semi_clearance_in, 0.0, 5.0, "in");
  Model m;
  m.vehicle = vp;
  m.wheel_rail = wp;
  validate(vp);  // once per model, then derived once: the law and the elements share it
  validate(wp);
  m.derived = derive(vp);
  m.law = wheelrail::make_law(vp, wp, m.derived);
  if (profile_law) {
    if (wp.rail_restraint_slope_in_per_kip > 0.0)
      throw InputError("wheel_rail.rail_restraint_slope_in_per_kip",
                       "value " + detail::format_number(wp.rail_restraint_slope_in_per_kip) +
                           " in/kip: rails that yield belong to the approximate law; with wheel_rail.law = profile "
                           "it must be 0 (the profile law's flanged rail has its own lateral stiffness, "
                           "wheel_rail.flange_lead_stiffness)");
    if (!(std::fabs(profile_law->params.nominal_semi_clearance_in - semi_clearance_in) <= 1e-12))
      throw InputError("profile_law.nominal_semi_clearance_in",
                       "value " + detail::format_number(profile_law->params.nominal_semi_clearance_in) +
                           " in differs from the model's semi-clearance " + detail::format_number(semi_clearance_in) +
                           " in at the track's nominal gauge");
    m.profile_law = std::move(profile_law);
  }
  m.elements = suspension::make_elements(vp, m.derived);
  m.speed = speed_in_s;
  m.nominal_semi_clearance = semi_clearance_in;
  m.truck_x = {vp.truck_semi_spacing, -vp.truck_semi_spacing};
  m.truck_sign = {1.0, -1.0};
  m.axle_offset = {vp.half_wheelbase, -vp.half_wheelbase, vp.half_wheelbase, -vp.half_wheelbase};

  // App. B.2: the diagonal mass matrix
  Coords& M = m.mass;
  M[body_lateral] = vp.body_mass;
  M[body_vertical] = vp.body_mass;
  M[body_roll] = vp.body_roll_inertia;
  M[body_pitch] = vp.body_pitch_inertia;
  M[body_yaw] = vp.body_yaw_inertia;
  M[body_twist] = vp.body_twist_modal_inertia;
  M[body_vertical_bending] = vp.body_vertical_bending_modal_mass;
  M[body_lateral_bending] = vp.body_lateral_bending_modal_mass;
  for (int t = 0; t < 2; ++t) {
    const double a = vp.half_wheelbase, w = vp.spring_group_semi_spacing;
    M[truck_lateral(t)] = 2.0 * vp.sideframe_mass + 2.0 * vp.wheelset_mass;
    M[truck_yaw(t)] = vp.bolster_yaw_inertia + 2.0 * w * w * vp.sideframe_mass + 2.0 * vp.wheelset_yaw_inertia;
    M[truck_sideframe_yaw(t)] = 2.0 * vp.sideframe_yaw_inertia + 2.0 * a * a * vp.wheelset_mass;
    M[bolster_roll(t)] = vp.bolster_roll_inertia;
  }

  // App. B.3.1-B.3.6: the local coordinates' dependence on the coordinates
  ConnectionMatrix& C = m.geometry;
  const double ht = vp.cg_height_above_centerplate, wsg = vp.spring_group_semi_spacing;
  for (int t = 0; t < 2; ++t) {
    const double x = m.truck_x[t], s = m.truck_sign[t];
    // B.3.2 y_local = y_C + H_T phi_C + X psi_C + s H_T G_x xi_x + G_z xi_z - y_T (+ H_SG phi_T)
    const int lat = truck_connection(t, c_lateral);
    C(lat, body_lateral) = 1.0;
    C(lat, body_roll) = ht;
    C(lat, body_yaw) = x;
    C(lat, body_twist) = s * ht * vp.twist_mode_at_truck;
    C(lat, body_lateral_bending) = vp.lateral_bending_mode_at_truck;
    C(lat, truck_lateral(t)) = -1.0;
    // B.3.3 z_local(R,L) = z_C - X theta_C + G_y xi_y -+ W_SG (phi_BT - phi_T) - z_T
    for (int side = 0; side < 2; ++side) {
      const int v = truck_connection(t, side == 0 ? c_vertical_right : c_vertical_left);
      C(v, body_vertical) = 1.0;
      C(v, body_pitch) = -x;
      C(v, body_vertical_bending) = vp.vertical_bending_mode_at_truck;
      C(v, bolster_roll(t)) = side == 0 ? -wsg : wsg;
    }
    // B.3.4 phi_R = phi_C + s G_x xi_x - phi_BT
    const int roll = truck_connection(t, c_roll);
    C(roll, body_roll) = 1.0;
    C(roll, body_twist) = s * vp.twist_mode_at_truck;
    C(roll, bolster_roll(t)) = -1.0;
    // B.3.5 psi_local = psi_C + s G'_z xi_z - psi_T
    const int yaw = truck_connection(t, c_yaw);
    C(yaw, body_yaw) = 1.0;
    C(yaw, body_lateral_bending) = s * vp.lateral_bending_slope_at_truck;
    C(yaw, truck_yaw(t)) = -1.0;
    // B.3.6 psi_rel = psi_T - gamma_T
    const int tram = truck_connection(t, c_tram);
    C(tram, truck_yaw(t)) = 1.0;
    C(tram, truck_sideframe_yaw(t)) = -1.0;
  }
  for (int i = 0; i < 4; ++i) {
    const int t = i / 2;
    // B.3.1 y_i = y_T + a_i gamma_T (- a_i kappa X_T - y_Ri); psi_i = psi_T (- kappa (X_T + a_i))
    C(axle_lateral_connection(i), truck_lateral(t)) = 1.0;
    C(axle_lateral_connection(i), truck_sideframe_yaw(t)) = m.axle_offset[i];
    C(axle_yaw_connection(i), truck_yaw(t)) = 1.0;
  }

  // the track's part of each local coordinate; kappa = psi_R / L_T and v/R = Delta V / B
  ConnectionInputMatrix& P = m.input_position;
  ConnectionInputMatrix& Pr = m.input_rate;
  const double hsg = vp.bolster_height;
  for (int t = 0; t < 2; ++t) {
    P(truck_connection(t, c_lateral), u_roll(t)) = hsg;  // B.3.2: + H_SG phi_T
    Pr(truck_connection(t, c_lateral), u_roll_rate(t)) = hsg;
    for (int side = 0; side < 2; ++side) {  // B.3.3: +- W_SG phi_T - z_T
      const int k = truck_connection(t, side == 0 ? c_vertical_right : c_vertical_left);
      const double w = side == 0 ? wsg : -wsg;
      P(k, u_roll(t)) = w;
      P(k, u_heave(t)) = -1.0;
      Pr(k, u_roll_rate(t)) = w;
      Pr(k, u_heave_rate(t)) = -1.0;
    }
  }
  for (int i = 0; i < 4; ++i) {
    const double a = m.axle_offset[i], xt = m.truck_x[i / 2], lt = vp.truck_semi_spacing;
    P(axle_lateral_connection(i), u_truck_yaw) = -a * xt / lt;
    P(axle_lateral_connection(i), u_align(i)) = -1.0;
    // the lateral creepage uses the wheelset's own velocity (B.3.1: y_A1' = y_A' + A gamma_A')
    // psi_i = psi_T - (the track's heading at the axle relative to the chord; (X_T + a_i)/R on a
    // constant curve, App. B.3.1), and its rate adds the chord's yaw rate (v/R: B.3.1's + v/R)
    P(axle_yaw_connection(i), u_heading(i)) = -1.0;
    Pr(axle_yaw_connection(i), u_chord_yaw_rate) = 1.0;
  }

  // App. B.2 linear generalised forces
  const double wc_ht = m.derived.body_weight * ht, gx = vp.twist_mode_at_truck;
  m.external_stiffness[body_roll] = wc_ht;  // T_GA + T_GB, T_G = W_C H_T (phi_C +- G_x xi_x)/2
  m.external_stiffness[body_twist] =
      wc_ht * gx * gx - vp.body_twist_modal_inertia * vp.twist_frequency * vp.twist_frequency;  // G_x (T_GA - T_GB)
  m.external_stiffness[body_vertical_bending] =
      -vp.body_vertical_bending_modal_mass * vp.vertical_bending_frequency * vp.vertical_bending_frequency;
  m.external_stiffness[body_lateral_bending] =
      -vp.body_lateral_bending_modal_mass * vp.lateral_bending_frequency * vp.lateral_bending_frequency;
  m.external_input(body_lateral, u_unbalance) = -vp.body_mass * vp.gravity;  // -F_yC = -M_C g eps
  for (int t = 0; t < 2; ++t)                                                // -F_GT = -2 g (M_W + M_S) eps
    m.external_input(truck_lateral(t), u_unbalance_truck(t)) = -2.0 * vp.gravity * (vp.wheelset_mass + vp.sideframe_mass);
  extract_rows(m.geometry, m.geometry_rows);
  extract_rows(m.input_position, m.input_position_rows);
  extract_rows(m.input_rate, m.input_rate_rows);
  extract_rows(m.external_input, m.external_input_rows);
  return m;
}

void evaluate(const Model& m, const State& x, const InputVector& u, Data& d) {
  const VehicleParams& vp = m.vehicle;
  const suspension::Elements& el = m.elements;
  const double hsg = vp.bolster_height, wsg = vp.spring_group_semi_spacing, v = m.speed;
  Coords q, qd;
  for (int k = 0; k < kDof; ++k) {
    q[k] = x[2 * k];
    qd[k] = x[2 * k + 1];
  }
  // l = C q + P u, l' = C q' + P_rate u (sparse rows of the same matrices)
  for (int c = 0; c < kConnections; ++c) {
    d.local[c] = m.geometry_rows[c].dot(q) + m.input_position_rows[c].dot(u);
    d.local_rate[c] = m.geometry_rows[c].dot(qd) + m.input_rate_rows[c].dot(u);
  }
  for (int i = 0; i < 4; ++i) d.semi_clearance[i] = m.nominal_semi_clearance + 0.5 * u[u_gauge(i)];  // B.3.7 CR_i

  // suspension forces (App. B.3.2-B.3.6)
  ConnectionVector& f = d.force;
  for (int t = 0; t < 2; ++t) {
    const int lat = truck_connection(t, c_lateral);
    f[lat] =
        suspension::lateral_spring(el, d.local[lat]).value + suspension::lateral_damper(el, d.local_rate[lat]).value;
    d.truck_lateral_force[t] = f[lat];
    for (Connection c : {c_vertical_right, c_vertical_left}) {
      const int k = truck_connection(t, c);
      f[k] = suspension::vertical_spring(el, d.local[k]).value + suspension::snubber(el, d.local_rate[k]).value;
    }
    const int roll = truck_connection(t, c_roll), yaw = truck_connection(t, c_yaw), tram = truck_connection(t, c_tram);
    f[roll] = suspension::roll_moment(el, d.local[roll]).value;
    f[yaw] = suspension::centerplate_friction(el, d.local_rate[yaw]).value;
    f[tram] = suspension::tramming_torque(el, d.local[tram]).value;
  }

  // App. B.2.6 wheel loads: equalization (both wheels of a side carry the same load) and the
  // truck's vertical and roll balance about the rails:
  //   -F_zL - F_zR = 2 dV_L + 2 dV_R
  //   H_SG (F_yT - F_GT) + W_SG (F_zR - F_zL) = 2B (dV_L - dV_R)
  const double two_b = 2.0 * vp.half_contact_distance;
  for (int t = 0; t < 2; ++t) {
    // B.3.2 F_GT = 2 g (M_W + M_S) eps, eps at the truck
    const double f_g = -m.external_input(truck_lateral(t), u_unbalance_truck(t)) * u[u_unbalance_truck(t)];
    const double fzr = f[truck_connection(t, c_vertical_right)], fzl = f[truck_connection(t, c_vertical_left)];
    const double sum = -(fzl + fzr) / 2.0;                                                     // dV_L + dV_R
    const double diff = (hsg * (d.truck_lateral_force[t] - f_g) + wsg * (fzr - fzl)) / two_b;  // dV_L - dV_R
    d.load_left[t] = m.derived.static_wheel_load + 0.5 * (sum + diff);
    d.load_right[t] = m.derived.static_wheel_load + 0.5 * (sum - diff);
  }

  // §3.3 (or the profile law, contact/law.hpp) wheel/rail forces of each axle
  for (int i = 0; i < 4; ++i) {
    const int t = i / 2;
    wheelrail::WheelsetState w;
    w.y = d.local[axle_lateral_connection(i)];
    w.psi = d.local[axle_yaw_connection(i)];
    w.y_dot = d.local_rate[axle_lateral_connection(i)];
    w.psi_dot = d.local_rate[axle_yaw_connection(i)];
    w.speed = v;
    w.load_left = d.load_left[t];
    w.load_right = d.load_right[t];
    w.semi_clearance = d.semi_clearance[i];
    d.wheelset[i] = wheelset_forces(m, w);
    f[axle_lateral_connection(i)] = d.wheelset[i].net_force();
    f[axle_yaw_connection(i)] = d.wheelset[i].yaw_moment;
  }

  // generalised forces: -C^T f through the connections, plus the linear terms of App. B.2
  Coords& Q = d.generalized_force;
  for (int k = 0; k < kDof; ++k) Q[k] = m.external_stiffness[k] * q[k] + m.external_input_rows[k].dot(u);
  for (int c = 0; c < kConnections; ++c)  // -C^T f
    for (int t = 0; t < m.geometry_rows[c].size; ++t) {
      const auto& term = m.geometry_rows[c].terms[t];
      Q[term.index] -= term.coefficient * f[c];
    }
  d.acceleration = Q.cwiseQuotient(m.mass);
}

namespace {

// a set of the 32 state columns, bit j for column j
using Columns = std::uint32_t;
static_assert(kStates <= 32, "model::jacobian's column sets hold 32 states");

// the lowest column of a nonempty set
inline int lowest(Columns set) {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_ctz(set);
#else
  int j = 0;
  while (!((set >> j) & 1u)) ++j;
  return j;
#endif
}

// the columns a connection's coordinate (and its rate) depends on: C_c's displacements and rates
Columns connection_columns(const Model& m, int c) {
  Columns out = 0;
  const SparseRow& r = m.geometry_rows[c];
  for (int t = 0; t < r.size; ++t) out |= Columns{3} << (2 * r.terms[t].index);
  return out;
}

}  // namespace

void jacobian(const Model& m, const State& x, const InputVector& u, Data& d, StateMatrix& J, double fd_step) {
  evaluate(m, x, u, d);
  const VehicleParams& vp = m.vehicle;
  const suspension::Elements& el = m.elements;
  // G = d f / d x: each connection force's gradient over the 32 states. l_c = C_c q + ..., so
  // d l_c / d x has C_c on the displacement columns and d l'_c / d x the same on the rates'.
  // Only the columns a row can depend on (`cols`) are formed and used: every other entry of
  // G is zero, so skipping it leaves each sum as it was, to the bit (with finite slopes; a
  // non-finite one makes the row non-finite either way).
  Eigen::Matrix<double, kConnections, kStates> G = Eigen::Matrix<double, kConnections, kStates>::Zero();
  std::array<Columns, kConnections> cols{};
  for (int c = 0; c < kConnections; ++c) cols[c] = connection_columns(m, c);
  const auto each = [](Columns set, auto&& f) {
    for (; set != 0; set &= set - 1) f(lowest(set));
  };
  const auto add = [&](int row, int c, double position_slope, double rate_slope) {
    const SparseRow& r = m.geometry_rows[c];
    for (int t = 0; t < r.size; ++t) {
      G(row, 2 * r.terms[t].index) += position_slope * r.terms[t].coefficient;
      G(row, 2 * r.terms[t].index + 1) += rate_slope * r.terms[t].coefficient;
    }
  };
  // the suspension elements by their slopes (App. B.3.2-B.3.6)
  for (int t = 0; t < 2; ++t) {
    const int lat = truck_connection(t, c_lateral);
    add(lat, lat, suspension::lateral_spring(el, d.local[lat]).slope,
        suspension::lateral_damper(el, d.local_rate[lat]).slope);
    for (Connection c : {c_vertical_right, c_vertical_left}) {
      const int k = truck_connection(t, c);
      add(k, k, suspension::vertical_spring(el, d.local[k]).slope, suspension::snubber(el, d.local_rate[k]).slope);
    }
    const int roll = truck_connection(t, c_roll), yaw = truck_connection(t, c_yaw), tram = truck_connection(t, c_tram);
    add(roll, roll, suspension::roll_moment(el, d.local[roll]).slope, 0.0);
    add(yaw, yaw, 0.0, suspension::centerplate_friction(el, d.local_rate[yaw]).slope);
    add(tram, tram, suspension::tramming_torque(el, d.local[tram]).slope, 0.0);
  }
  // App. B.2.6: the wheel loads' gradients through the truck balance
  const double two_b = 2.0 * vp.half_contact_distance, hsg = vp.bolster_height, wsg = vp.spring_group_semi_spacing;
  std::array<StateRow, 2> load_left, load_right;
  std::array<Columns, 2> load_cols{};
  for (int t = 0; t < 2; ++t) {
    const int vr = truck_connection(t, c_vertical_right), vl = truck_connection(t, c_vertical_left),
              lat = truck_connection(t, c_lateral);
    load_cols[t] = cols[vr] | cols[vl] | cols[lat];
    load_left[t].setZero();
    load_right[t].setZero();
    each(load_cols[t], [&](int j) {
      const double fzr = G(vr, j), fzl = G(vl, j);
      const double sum = -0.5 * (fzl + fzr);
      const double diff = (hsg * G(lat, j) + wsg * (fzr - fzl)) / two_b;
      load_left[t][j] = 0.5 * (sum + diff);
      load_right[t][j] = 0.5 * (sum - diff);
    });
  }
  // §3.3: each axle's wheel/rail forces, differenced in their six arguments
  for (int i = 0; i < 4; ++i) {
    const int t = i / 2, cy = axle_lateral_connection(i), cp = axle_yaw_connection(i);
    wheelrail::WheelsetState w;
    w.y = d.local[cy];
    w.psi = d.local[cp];
    w.y_dot = d.local_rate[cy];
    w.psi_dot = d.local_rate[cp];
    w.speed = m.speed;
    w.load_left = d.load_left[t];
    w.load_right = d.load_right[t];
    w.semi_clearance = d.semi_clearance[i];
    const double f0 = d.wheelset[i].net_force(), m0 = d.wheelset[i].yaw_moment;
    double df[6], dm[6];
    double* args[6] = {&w.y, &w.psi, &w.y_dot, &w.psi_dot, &w.load_left, &w.load_right};
    const double typical[6] = {1e-2, 1e-2, 1.0, 1e-2, 1.0, 1.0};  // in, rad, in/s, rad/s, lb, lb
    for (int a = 0; a < 6; ++a) {
      const double keep = *args[a], h = fd_step * std::max(std::fabs(keep), typical[a]);
      *args[a] = keep + h;
      const wheelrail::WheelsetForces p = wheelset_forces(m, w);
      *args[a] = keep;
      df[a] = (p.net_force() - f0) / h;
      dm[a] = (p.yaw_moment - m0) / h;
    }
    const Columns axle = cols[cy] | cols[cp] | load_cols[t];
    add(cy, cy, df[0], df[2]);
    add(cy, cp, df[1], df[3]);
    each(load_cols[t], [&](int j) { G(cy, j) += df[4] * load_left[t][j] + df[5] * load_right[t][j]; });
    add(cp, cy, dm[0], dm[2]);
    add(cp, cp, dm[1], dm[3]);
    each(load_cols[t], [&](int j) { G(cp, j) += dm[4] * load_left[t][j] + dm[5] * load_right[t][j]; });
    cols[cy] = cols[cp] = axle;
  }
  // x' = (q', M^-1 Q), Q = Q_lin(q, u) - C^T f
  J.setZero();
  std::array<Columns, kDof> row_cols{};
  for (int k = 0; k < kDof; ++k) {
    J(2 * k, 2 * k + 1) = 1.0;
    J(2 * k + 1, 2 * k) = m.external_stiffness[k];
    row_cols[k] = Columns{1} << (2 * k);
  }
  for (int c = 0; c < kConnections; ++c)
    for (int t = 0; t < m.geometry_rows[c].size; ++t) {
      const auto& term = m.geometry_rows[c].terms[t];
      const int r = 2 * term.index + 1;
      each(cols[c], [&](int j) { J(r, j) -= term.coefficient * G(c, j); });
      row_cols[term.index] |= cols[c];
    }
  for (int k = 0; k < kDof; ++k) each(row_cols[k], [&](int j) { J(2 * k + 1, j) /= m.mass[k]; });
}

}  // namespace simcar::model
