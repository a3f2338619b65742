#pragma once
/// \file state.hpp
/// The 16 degrees of freedom and 32 states of the vehicle, in the report's order (App. C.5):
/// state 2k is coordinate k, state 2k+1 its rate.
///
/// Frame (one place, used everywhere): x forward, y toward the LEFT rail, z UP. Roll positive
/// left side up, pitch positive nose down, yaw positive nose LEFT (right-handed about x, y, z).
/// Coordinates are perturbations from the static balanced equilibrium, measured from the chord
/// through the two truck centres on the track centreline (App. B.2, B.3.1).

#include <Eigen/Core>

#include "simcar/build_config.hpp"

// The library's structs hold fixed-size Eigen objects, whose alignment (and with it every such
// struct's layout) Eigen takes from the instruction set unless told: the library pins it
// (SIMCAR_EIGEN_STATIC_ALIGN_BYTES, 16 by default) and the simcar::simcar target passes it on
// as EIGEN_MAX_STATIC_ALIGN_BYTES (and EIGEN_MAX_ALIGN_BYTES). A program compiled without it for AVX or AVX-512
// (-march=native) would silently disagree with the library on where each member lies.
#if EIGEN_MAX_STATIC_ALIGN_BYTES != SIMCAR_EIGEN_STATIC_ALIGN_BYTES
#error "simcar: define EIGEN_MAX_STATIC_ALIGN_BYTES as SIMCAR_EIGEN_STATIC_ALIGN_BYTES (simcar/build_config.hpp) before any Eigen header, as the simcar::simcar CMake target does: the library's structs hold fixed-size Eigen objects aligned so, and with another alignment they change layout"
#endif

namespace simcar::model {

inline constexpr int kDof = 16;
inline constexpr int kStates = 2 * kDof;
/// The report's 19 inputs (App. C.3.4) and 7 more for a curvature and cant that vary along the
/// track (spirals, geometry files; track/inputs.hpp): on a constant curve they carry exactly
/// what the report's u_2, u_3 and u_1 gave the axles and trucks.
inline constexpr int kReportInputs = 19;
inline constexpr int kInputs = kReportInputs + 7;

using State = Eigen::Matrix<double, kStates, 1>;
using Coords = Eigen::Matrix<double, kDof, 1>;
using InputVector = Eigen::Matrix<double, kInputs, 1>;

/// Generalised coordinates (index into Coords; state index = 2 * coordinate).
enum Dof : int {
  body_lateral = 0,       ///< y_C, in
  body_vertical,          ///< z_C, in
  body_roll,              ///< phi_C, rad
  body_pitch,             ///< theta_C, rad
  body_yaw,               ///< psi_C, rad
  body_twist,             ///< xi_x, rad (modal)
  body_vertical_bending,  ///< xi_y (modal)
  body_lateral_bending,   ///< xi_z (modal)
  truck_a_lateral,        ///< y_A, in
  truck_a_yaw,            ///< psi_A, rad: wheelset (bolster) yaw
  truck_a_sideframe_yaw,  ///< gamma_A, rad: carries the axles' lateral offsets A gamma_A
  truck_b_lateral,        ///< y_B
  truck_b_yaw,            ///< psi_B
  truck_b_sideframe_yaw,  ///< gamma_B
  bolster_a_roll,         ///< phi_BA, rad
  bolster_b_roll,         ///< phi_BB, rad
};

/// The body's coordinates are 0..7; the trucks' and bolsters' 8..15 (the "hard" states
/// that state reduction makes algebraic, App. B.4.2).
inline constexpr int kBodyDof = 8;
inline constexpr int kTruckDof = 8;

constexpr int truck_lateral(int t) { return truck_a_lateral + 3 * t; }
constexpr int truck_yaw(int t) { return truck_a_yaw + 3 * t; }
constexpr int truck_sideframe_yaw(int t) { return truck_a_sideframe_yaw + 3 * t; }
constexpr int bolster_roll(int t) { return bolster_a_roll + t; }

/// The inputs u_1..u_19 (App. C.3.4), index 0 = u_1.
enum Input : int {
  u_unbalance = 0,          ///< eps, rad (+ toward -y: the curve-to-the-left form)
  u_rail_speed_difference,  ///< Delta V = v B / R, in/s
  u_truck_yaw,              ///< psi_R = L_T / R, rad
  u_align_1,
  u_align_2,
  u_heave_a,
  u_heave_rate_a,
  u_roll_a,
  u_roll_rate_a,
  u_align_3,
  u_align_4,
  u_heave_b,
  u_heave_rate_b,
  u_roll_b,
  u_roll_rate_b,
  u_gauge_1,
  u_gauge_2,
  u_gauge_3,
  u_gauge_4,
  u_heading_1,         ///< track heading at axle 1 relative to the body chord, rad (constant curve: (X_T + a) / R)
  u_heading_2,
  u_heading_3,
  u_heading_4,
  u_chord_yaw_rate,    ///< the chord's yaw rate, rad/s (constant curve: v / R = Delta V / B)
  u_unbalance_a,       ///< eps at truck A, rad (constant curve: u_1)
  u_unbalance_b,
};

constexpr int u_align(int axle) { return axle < 2 ? u_align_1 + axle : u_align_3 + (axle - 2); }
constexpr int u_heave(int t) { return t == 0 ? u_heave_a : u_heave_b; }
constexpr int u_heave_rate(int t) { return t == 0 ? u_heave_rate_a : u_heave_rate_b; }
constexpr int u_roll(int t) { return t == 0 ? u_roll_a : u_roll_b; }
constexpr int u_roll_rate(int t) { return t == 0 ? u_roll_rate_a : u_roll_rate_b; }
constexpr int u_gauge(int axle) { return u_gauge_1 + axle; }
constexpr int u_heading(int axle) { return u_heading_1 + axle; }
constexpr int u_unbalance_truck(int t) { return t == 0 ? u_unbalance_a : u_unbalance_b; }

}  // namespace simcar::model
