#pragma once
/// \file vehicle.hpp
/// The one place that assembles the freight car of App. B.2: 16 degrees of freedom, the
/// suspension and wheel/rail elements acting through their local coordinates (App. B.3), the
/// wheel loads from equalization and truck roll balance (App. B.2.6).
///
/// Structure. Every element acts through a *connection*: a local coordinate that is a linear
/// combination of the coordinates, l = C q + (input terms), with rate l' = C q' + (input
/// terms). Its force f acts on the coordinates as the generalised force -C^T f (virtual work),
/// which reproduces every coupling term of the equations of App. B.2 (docs/components.md). The remaining
/// generalised forces are linear: the body's modal stiffnesses, gravity's overturning moment
/// T_G and the unbalanced centrifugal forces. So
///     M q'' = Q(q, q', u) = Q_lin(q, u) - C^T f(l, l', u)
/// with M diagonal; model/linear.hpp derives the report's x' = F x + D f + G u from it.
///
/// Model (immutable, built once per scenario) and Data (a workspace the evaluation fills) are
/// separate, as in Pinocchio and MuJoCo. Evaluating allocates nothing.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "simcar/contact/law.hpp"

#include "simcar/model/state.hpp"
#include "simcar/params/vehicle.hpp"
#include "simcar/params/wheelrail.hpp"
#include "simcar/suspension/elements.hpp"
#include "simcar/wheelrail/approximate.hpp"

namespace simcar::model {

/// The connections (local coordinates) of App. B.3, six per truck and two per axle.
enum Connection : int {
  c_lateral = 0,     ///< y_local (App. B.3.2): lateral spring and damper
  c_vertical_right,  ///< z_local(R) (App. B.3.3): right spring group and snubber
  c_vertical_left,   ///< z_local(L)
  c_roll,            ///< phi_R (App. B.3.4): body/bolster roll moment
  c_yaw,             ///< psi_local (App. B.3.5): centreplate friction (on the rate)
  c_tram,            ///< psi_rel (App. B.3.6): tramming torque
};
inline constexpr int kTruckConnections = 6;
inline constexpr int kConnections = 2 * kTruckConnections + 2 * 4;
constexpr int truck_connection(int t, Connection c) { return kTruckConnections * t + c; }
/// y_i (App. B.3.1): axle i's lateral position relative to the rails (wheel/rail forces).
constexpr int axle_lateral_connection(int axle) { return 2 * kTruckConnections + 2 * axle; }
/// psi_i: axle i's yaw relative to the track tangent (wheel/rail yaw moment).
constexpr int axle_yaw_connection(int axle) { return 2 * kTruckConnections + 2 * axle + 1; }

using ConnectionVector = Eigen::Matrix<double, kConnections, 1>;
using ConnectionMatrix = Eigen::Matrix<double, kConnections, kDof>;
using ConnectionInputMatrix = Eigen::Matrix<double, kConnections, kInputs>;
using CoordInputMatrix = Eigen::Matrix<double, kDof, kInputs>;

/// A sparse row of one of the model's matrices (the evaluation's hot path uses these; the
/// dense matrices they are extracted from stay the definition).
struct SparseRow {
  struct Term {
    int index;
    double coefficient;
  };
  std::array<Term, 8> terms{};
  int size = 0;
  template <class Vector>
  double dot(const Vector& v) const {
    double s = 0.0;
    for (int k = 0; k < size; ++k) s += terms[k].coefficient * v[terms[k].index];
    return s;
  }
};

struct Model {
  VehicleParams vehicle;
  WheelRailParams wheel_rail;
  DerivedVehicle derived{};
  /// The approximate law's constants (§3.3). Always built: with the profile law too they give
  /// the linear model (linear.hpp), which the integrators and the steady solver use only to
  /// scale residuals and for the reduced-lagged scheme's F22.
  wheelrail::Law law{};
  /// The profile-based law (contact/law.hpp, WheelRailLaw::profile) when set; unset: the
  /// approximate law. Read through model::wheelset_forces below, the one seam.
  std::optional<contact::ProfileLaw> profile_law;
  suspension::Elements elements{};
  double speed = 0;                   ///< v, in/s
  double nominal_semi_clearance = 0;  ///< CR at the track's nominal gauge, in
  Coords mass = Coords::Zero();       ///< diagonal of M (App. B.2)
  /// The connections: l = C q + P u, l' = C q' + P_rate u (App. B.3.1-B.3.6).
  ConnectionMatrix geometry = ConnectionMatrix::Zero();                  ///< C
  ConnectionInputMatrix input_position = ConnectionInputMatrix::Zero();  ///< P
  ConnectionInputMatrix input_rate = ConnectionInputMatrix::Zero();      ///< P_rate
  /// The linear generalised forces: Q_lin = diag(external_stiffness) q + external_input u
  /// (modal stiffnesses, gravity's T_G, the centrifugal forces F_yC and F_GT).
  Coords external_stiffness = Coords::Zero();
  CoordInputMatrix external_input = CoordInputMatrix::Zero();
  /// The same matrices as sparse rows, extracted by make_model.
  std::array<SparseRow, kConnections> geometry_rows{}, input_position_rows{}, input_rate_rows{};
  std::array<SparseRow, kDof> external_input_rows{};
  std::array<double, 2> truck_x{};      ///< X_T: +L_T (A), -L_T (B)
  std::array<double, 2> truck_sign{};   ///< +1 (A), -1 (B): sign of the antisymmetric modes at T
  std::array<double, 4> axle_offset{};  ///< a_i: +A, -A, +A, -A (front, rear axle of a truck)
};

/// Builds the model for a car at speed `speed_in_s` (> 0) on a track whose nominal gauge
/// gives the semi-clearance `semi_clearance_in`. Validates the parameters. With `profile_law`
/// the wheel/rail forces come from it (its nominal_semi_clearance_in must be
/// `semi_clearance_in`, and the rails must be rigid: rails that yield,
/// wheel_rail.rail_restraint_slope_in_per_kip > 0, are the approximate law's; InputError).
Model make_model(const VehicleParams& vp, const WheelRailParams& wp, double speed_in_s, double semi_clearance_in,
                 std::optional<contact::ProfileLaw> profile_law = std::nullopt);

/// The wheel/rail forces of one wheelset under the model's law: the approximate law of §3.3
/// or the profile law. The one place the model calls a wheel/rail law (evaluate, jacobian).
inline wheelrail::WheelsetForces wheelset_forces(const Model& m, const wheelrail::WheelsetState& w) {
  return m.profile_law ? contact::wheelset_forces(*m.profile_law, w) : wheelrail::wheelset_forces(m.law, w);
}

/// Everything one evaluation computes (a workspace; reuse it between calls).
struct Data {
  ConnectionVector local = ConnectionVector::Zero();       ///< l, each connection's coordinate
  ConnectionVector local_rate = ConnectionVector::Zero();  ///< l'
  ConnectionVector force = ConnectionVector::Zero();       ///< f: each connection's force/moment
  std::array<wheelrail::WheelsetForces, 4> wheelset{};     ///< wheel/rail forces per axle
  std::array<double, 4> semi_clearance{};                  ///< CR_i, in
  std::array<double, 2> load_left{}, load_right{};         ///< wheel vertical loads per truck side, lb
  std::array<double, 2> truck_lateral_force{};             ///< F_yA, F_yB (spring + damper), lb
  Coords generalized_force = Coords::Zero();               ///< Q
  Coords acceleration = Coords::Zero();                    ///< q'' = Q / M (where M > 0)
};

/// App. B.2-B.3: fills `d` for state x (report order) and inputs u (u_1..u_19).
void evaluate(const Model& m, const State& x, const InputVector& u, Data& d);

using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
using StateRow = Eigen::Matrix<double, 1, kStates>;

/// J = d x' / d x of the full-model derivative at (x, u), assembled from the elements' own
/// slopes (App. B.2-B.3 differentiated by the chain rule through the connections): each
/// suspension element by the slope it returns (suspension/elements.hpp), the wheel loads
/// through App. B.2.6's truck balance, and each axle's wheel/rail forces by forward differences
/// (relative step `fd_step`) in their six arguments y, psi, y', psi' and the two wheel loads,
/// the only part differenced (24 calls of the wheel/rail law instead of 33 model evaluations).
/// Leaves `d` evaluated at (x, u). Tested against differences of the whole model.
void jacobian(const Model& m, const State& x, const InputVector& u, Data& d, StateMatrix& J, double fd_step = 1e-7);

/// The full-model state derivative x' = (q', M^-1 Q).
inline void derivative(const Model& m, const State& x, const InputVector& u, Data& d, State& xdot) {
  evaluate(m, x, u, d);
  for (int k = 0; k < kDof; ++k) {
    xdot[2 * k] = x[2 * k + 1];
    xdot[2 * k + 1] = d.acceleration[k];
  }
}

}  // namespace simcar::model
