#pragma once
/// \file simulate.hpp
/// Time integration of the vehicle over a track, three ways, with the same outputs:
///
///  - `full`: all 32 states with their masses, Boost.Odeint's adaptive Dormand-Prince 5(4)
///    with dense output (the reference; explicit, so its step follows the stiffest mode).
///  - `reduced-lagged`: SIMCAR's own scheme (App. B.4.2). Truck and bolster inertia are zero;
///    their velocities x_2 come from one step x_2,n+1 = x_2,n - F22^-1 Q_T(x_1,n, x_2,n, u_n+1)
///    with the linear F22 (exactly the report's x_2 = -F22^-1 (F21 x_1 + D_2 f + G_2 u) with f
///    from the previous step), then x_1,n+1 = x_1,n + dt/2 (x_1'(n) + x_1'(n+1)), where
///    x_1'(n+1) uses x_1,n with x_2,n+1 and u_n+1, as the report writes it.
///  - `reduced-newton`: the improvement asked for in §6.2.2. The same reduced model, but each
///    step solves the trapezoidal rule on x_1 together with the algebraic truck equations
///    Q_T(x_1,n+1, x_2,n+1, u_n+1) = 0, by Newton to a tolerance, so the result depends on the
///    step only through the integration error. The truck displacements (whose velocities are
///    algebraic) use backward Euler (L-stable, stiffly accurate), the body the trapezoidal
///    rule: the trapezoidal rule on the trucks lets a velocity fixed by a position constraint
///    oscillate and grow, and verdicts at the edge then change with the step (simulate.cpp).
///    Singular cases: where saturated elements stop a truck equation from depending on its
///    velocity, the coupled system stays regular as long as the equation still depends on
///    its position (it then fixes the position, and the trapezoidal relation the velocity).
///    Only if the Newton matrix is found singular, or Newton fails after a fresh Jacobian, is
///    the step retried with the trucks' own inertia put back into their equations for that
///    step (implicit Euler on m_k q_k''), and the step is counted in `fallback_steps`.

#include <array>
#include <functional>
#include <string>

#include "simcar/core/choices.hpp"
#include "simcar/model/vehicle.hpp"
#include "simcar/track/geometry.hpp"
#include "simcar/track/inputs.hpp"

namespace simcar::integrate {

enum class Integrator { full, reduced_lagged, reduced_newton };
/// The names a scenario uses (core/choices.hpp).
constexpr std::array<Choice<Integrator>, 3> choices(Integrator) {
  return {{{Integrator::full, "full"},
           {Integrator::reduced_lagged, "reduced-lagged"},
           {Integrator::reduced_newton, "reduced-newton"}}};
}

/// "full", "reduced-lagged", "reduced-newton".
std::string to_string(Integrator i);
/// Throws InputError (field `integrator`) for any other name.
Integrator integrator_from_string(const std::string& name);

struct Settings {
  Integrator method = Integrator::reduced_newton;
  /// s: the step of the reduced integrators; the output interval of `full`.
  double dt = 0.005;
  double relative_tolerance = 1e-7;  ///< `full` only
  double absolute_tolerance = 1e-9;  ///< `full` only
};

/// The 19 track inputs as the model's input vector u_1..u_19.
/// The track inputs as the model's input vector: u_1..u_19 of App. C.3.4, then the chord
/// geometry of a varying curvature (model/state.hpp). A truck's roll input carries the design
/// cant's difference from the body's (zero on a constant curve).
inline model::InputVector input_vector(const track::Inputs& in) {
  const auto a = in.vector();
  model::InputVector u;
  for (int k = 0; k < model::kReportInputs; ++k) u[k] = a[static_cast<std::size_t>(k)];
  for (int t = 0; t < 2; ++t) {
    u[model::u_roll(t)] += in.truck[t].cant_roll;
    u[model::u_roll_rate(t)] += in.truck[t].cant_roll_rate;
    u[model::u_unbalance_truck(t)] = in.truck[t].unbalance;
  }
  for (int i = 0; i < 4; ++i) u[model::u_heading(i)] = in.axle[i].chord_heading;
  u[model::u_chord_yaw_rate] = in.chord_yaw_rate;
  return u;
}

/// The run's course: axle 1 is at start + v t along the track at time t.
struct Course {
  const track::Geometry* track = nullptr;
  track::CarGeometry car{};
  double start = 0;  ///< in
  double speed = 0;  ///< in/s
  double distance(double t) const { return start + speed * t; }
  track::Inputs inputs(double t) const { return track::inputs_at(*track, car, distance(t), speed); }
};

/// What an observer sees at each output time (valid during the call only).
struct Sample {
  double time;
  double distance;  ///< of axle 1, in
  const model::State& state;
  const model::Data& data;
  const track::Inputs& inputs;
};
using Observer = std::function<void(const Sample&)>;

/// A wheel whose flange is more than this beyond initial flange contact has climbed over the
/// rail head (the AAR flange is about 1 in deep): the car has derailed and the model of small
/// motions about the track no longer holds, so the run ends there (a result, not an error).
inline constexpr double kDerailedOverlapIn = 1.0;

/// The largest yaw of a wheelset relative to the track within the model's small-motion range,
/// rad (5.7 deg; steady curving at 15 deg needs about 1.1 deg, flange strikes about 2 deg). A run
/// that passes it before a flange has climbed kDerailedOverlapIn fails (NumericalError), as a
/// blow-up is not a derailment.
inline constexpr double kSmallMotionYawRad = 0.1;

struct Derailment {
  bool occurred = false;
  double time = 0;      ///< s
  double distance = 0;  ///< of axle 1, in
  int axle = 0;         ///< 1-4
  bool left = false;    ///< which wheel climbed
  double overlap = 0;   ///< in
};

struct RunStats {
  Derailment derailment;  ///< set when the run ended because a wheel climbed the rail
  long steps = 0;
  long evaluations = 0;  ///< model evaluations
  long jacobians = 0;    ///< Newton matrices formed (reduced-newton)
  long fallback_steps = 0;
  double simulated_time = 0;
};

/// Integrates from x0 at t = 0 for `duration` s, calling `observe` at t = 0 and every output
/// time. Ends early, with `derailment` set, when a wheel climbs past kDerailedOverlapIn.
/// Throws NumericalError (with time, distance and the failing equation) when a solve fails or
/// the state becomes non-finite or leaves the model's range.
RunStats simulate(const model::Model& m, const Course& course, const Settings& s, double duration,
                  const model::State& x0, const Observer& observe);

}  // namespace simcar::integrate
