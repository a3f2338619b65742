// Tests of the assembled vehicle (App. B) and its integrators against physics: rest on ideal
// tangent track, the linearization against finite differences, the left/right mirror,
// convergence in the step, agreement between integrators, and steady curving (§5.3).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <cstdio>
#include <random>
#include <vector>

#include "simcar/integrate/steady.hpp"
#include "simcar/run/run.hpp"
#include "simcar/model/linear.hpp"
#include "simcar/output/channels.hpp"

using namespace simcar;

namespace {

simcar::Scenario sample(int perturbed_rails = 4) {
  simcar::Scenario s = simcar::load_scenario("", {});
  s.track.perturbed_rail_lengths = perturbed_rails;
  return s;
}

// the time history of a run: the states and axle forces at every output
struct History {
  std::vector<model::State> x;
  std::vector<std::array<double, 8>> wheel_force;  // axle i left, right
  double peak_lead_left = -std::numeric_limits<double>::infinity();
};

History simulate(const simcar::Scenario& s) {
  const simcar::Prepared b(s);
  const integrate::SteadyState st = integrate::solve_steady(b.model, b.start_inputs());
  integrate::Settings set;
  set.method = s.integrator;
  set.dt = s.dt_s;
  History h;
  const double duration = b.geometry.length() / b.speed;
  integrate::simulate(b.model, b.course(), set, duration, st.x, [&](const integrate::Sample& smp) {
    h.x.push_back(smp.state);
    std::array<double, 8> f{};
    for (int i = 0; i < 4; ++i) {
      f[2 * i] = smp.data.wheelset[i].force_left;
      f[2 * i + 1] = smp.data.wheelset[i].force_right;
    }
    h.wheel_force.push_back(f);
    h.peak_lead_left = std::max(h.peak_lead_left, f[0]);
  });
  return h;
}

// the largest relative difference between run a and the mirror image of run b: lateral
// coordinates (y, roll, yaw, twist, lateral bending) change sign, vertical ones do not
double largest_mirror_difference(const History& a, const History& b) {
  static const std::array<bool, model::kDof> flips{true, false, true, false, true, true, false, true,
                                                   true, true,  true, true,  true, true, true,  true};
  double worst = 0.0;
  for (std::size_t i = 0; i < a.x.size(); ++i)
    for (int k = 0; k < model::kStates; ++k) {
      const double mirrored = flips[k / 2] ? -b.x[i][k] : b.x[i][k];
      worst = std::max(worst, std::fabs(a.x[i][k] - mirrored) / (1.0 + std::fabs(a.x[i][k])));
    }
  return worst;
}

}  // namespace

TEST_CASE("ideal tangent track: the car stays at rest at its static values", "[vehicle]") {
  for (const char* method : {"reduced-newton", "full", "reduced-lagged"}) {
    simcar::Scenario s = sample(2);
    s.track.curve_deg = 0.0;
    s.track.gauge_max_in = s.track.gauge_min_in;
    s.integrator = simcar::parse_choice<simcar::integrate::Integrator>("integrator", method);
    const simcar::RunResult r = simcar::run_scenario(s, {});
    INFO(method);
    CHECK(r.measures[0].peak < 1e-9);  // body roll, deg
    CHECK(r.measures[1].peak == Approx(simcar::Prepared(s).model.derived.static_wheel_load).epsilon(1e-12));
    CHECK(r.peak_axle1_left_force_lbf == Approx(0.0).margin(1e-6));
  }
}

TEST_CASE("linearization: F matches the finite-difference Jacobian; x' = F x + D f + G u exactly", "[vehicle]") {
  const simcar::Prepared b(sample());
  const model::Linearization lin = model::linearize(b.model);
  const model::ConnectionSlopes slopes = model::linear_slopes(b.model);
  model::Data d;
  model::State x0 = model::State::Zero(), f0, f1;
  const model::InputVector u0 = model::InputVector::Zero();
  model::derivative(b.model, x0, u0, d, f0);
  for (int j = 0; j < model::kStates; ++j) {
    model::State x = x0;
    x[j] = 1e-7;
    model::derivative(b.model, x, u0, d, f1);
    const model::State col = (f1 - f0) / 1e-7;
    INFO("state " << j + 1);
    CHECK((col - lin.F.col(j)).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + lin.F.col(j).cwiseAbs().maxCoeff()));
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    model::State x;
    for (int k = 0; k < model::kStates; ++k) x[k] = (k % 2 == 0 ? 0.05 : 0.5) * n(rng);
    for (int k : {model::body_roll, model::body_yaw, model::truck_a_yaw, model::truck_b_yaw, model::bolster_a_roll,
                  model::bolster_b_roll, model::truck_a_sideframe_yaw, model::truck_b_sideframe_yaw})
      x[2 * k] *= 0.05;
    const model::InputVector u = integrate::input_vector(b.course().inputs(3.0 + trial * 0.37));
    model::State xd;
    model::derivative(b.model, x, u, d, xd);
    const model::State rebuilt = lin.F * x + lin.D * model::nonlinear_part(slopes, d) + lin.G * u;
    CHECK((rebuilt - xd).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + xd.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("mirror: a left-hand curve with mirrored cusps gives the mirrored response", "[vehicle]") {
  // reduced-lagged is a fixed sequence of arithmetic: the model's symmetry shows to round-off.
  // reduced-newton at its fixed step stops its iteration at a tolerance (1e-9 in, 1e-6 in/s);
  // at its adaptive step (the default) the iteration stops at 0.05 of the error weights
  // (tolerance 1e-3 of each state's running peak) and the step follows the error estimate;
  // full's adaptive step control accepts errors up to its tolerance (rtol 1e-7): round-off in
  // either run changes where they stop, so their mirrored runs agree to the solver's
  // tolerance, not to round-off (the flange strikes amplify the difference).
  struct Case {
    const char* method;
    double dt_s, tolerance;
  };
  for (const auto& [method, dt_s, tolerance] : {Case{"reduced-lagged", 0.0005, 1e-10}, Case{"reduced-newton", 0.0005, 1e-5},
                                                Case{"reduced-newton", 0.0, 1e-4}, Case{"full", 0.0005, 1e-4}}) {
    simcar::Scenario right = sample(3);
    right.track.joints = simcar::JointLayout::symmetric;  // the cusped rail's joints at the same stations either way
    right.integrator = simcar::parse_choice<simcar::integrate::Integrator>("integrator", method);
    right.dt_s = dt_s;
    simcar::Scenario left = right;
    left.track.curve_direction = simcar::track::CurveDirection::left;
    const History a = simulate(right), b = simulate(left);
    REQUIRE(a.x.size() == b.x.size());
    const double worst = largest_mirror_difference(a, b);
    double worst_force = 0.0;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
      for (int ax = 0; ax < 4; ++ax) {
        worst_force = std::max(worst_force, std::fabs(a.wheel_force[i][2 * ax] + b.wheel_force[i][2 * ax + 1]));
        worst_force = std::max(worst_force, std::fabs(a.wheel_force[i][2 * ax + 1] + b.wheel_force[i][2 * ax]));
      }
    }
    std::printf("mirror (%s, dt %g s): largest state difference %.3g (relative), wheel force difference %.3g lb\n",
                method, dt_s, worst, worst_force);
    INFO(method << ", dt " << dt_s);
    CHECK(worst < tolerance);
    CHECK(worst_force < 3e4 * tolerance);  // lb, of forces up to 3e4 lb
  }
}

TEST_CASE("reduced-newton converges in the step: peak lead-axle force within 0.5 % when dt halves", "[vehicle]") {
  simcar::Scenario s = sample(6);
  s.dt_s = 0.001;
  const double coarse = simulate(s).peak_lead_left;
  s.dt_s = 0.0005;
  const double fine = simulate(s).peak_lead_left;
  std::printf("reduced-newton sample run, peak lead outer wheel force: dt 1 ms %.1f lb, 0.5 ms %.1f lb (%.3f %%)\n",
              coarse, fine, 100.0 * (coarse - fine) / fine);
  CHECK(std::fabs(coarse - fine) < 0.005 * fine);
}

TEST_CASE("full and reduced-newton agree in steady curving and on crosslevel roll", "[vehicle]") {
  // steady curving: identical equilibria (masses play no part)
  simcar::Scenario s = sample(0);
  s.track.curve_deg = 10.0;
  s.wheel_rail.friction = 0.375;
  s.track.gauge_max_in = s.track.gauge_min_in;
  s.integrator = simcar::integrate::Integrator::full;
  const double full_steady = simcar::run_scenario(s, {}).peak_axle1_left_force_lbf;
  s.integrator = simcar::integrate::Integrator::reduced_newton;
  const double reduced_steady = simcar::run_scenario(s, {}).peak_axle1_left_force_lbf;
  CHECK(full_steady == Approx(reduced_steady).epsilon(1e-4));
  // rock and roll on tangent: staggered 5/8 in low joints, tight gauge, 15 mph (no flange strikes)
  simcar::Scenario r = sample(6);
  r.track.curve_deg = 0.0;
  r.track.gauge_max_in = r.track.gauge_min_in;
  r.track.crosslevel_cusp_in = 0.625;
  r.integrator = simcar::integrate::Integrator::full;
  const auto full = simcar::run_scenario(r, {});
  r.integrator = simcar::integrate::Integrator::reduced_newton;
  const auto reduced = simcar::run_scenario(r, {});
  std::printf("crosslevel 5/8 in, 15 mph: peak roll full %.4f deg, reduced-newton %.4f deg\n", full.measures[0].peak,
              reduced.measures[0].peak);
  CHECK(reduced.measures[0].peak == Approx(full.measures[0].peak).epsilon(0.03));
}

TEST_CASE("sample run: the three integrators side by side", "[vehicle]") {
  // Reported, not asserted equal: at each flange strike after a cusped joint the full model's
  // truck inertia (2 M_S + 2 M_W = 21.4 lb s^2/in) drives the flange force to its cap, which
  // the massless trucks of state reduction cannot do (docs/vehicle.md).
  simcar::Scenario s = sample(6);
  std::printf("sample run (6 perturbed rails), peak lead outer wheel lateral force:\n");
  double reduced = 0, full = 0;
  for (const char* method : {"reduced-newton", "full", "reduced-lagged"}) {
    s.integrator = simcar::parse_choice<simcar::integrate::Integrator>("integrator", method);
    try {
      const auto r = simcar::run_scenario(s, {});
      std::printf("  %-15s %8.0f lb  (%.3f s wall)\n", method, r.peak_axle1_left_force_lbf, r.wall_time_s);
      if (s.integrator == simcar::integrate::Integrator::full) full = r.peak_axle1_left_force_lbf;
      if (s.integrator == simcar::integrate::Integrator::reduced_newton) reduced = r.peak_axle1_left_force_lbf;
    } catch (const NumericalError& e) {
      std::printf("  %-15s failed: %s\n", method, e.what());
    }
  }
  CHECK(full > reduced);  // inertia adds to the strike
}

TEST_CASE("steady curving in a 10 deg curve, mu 0.375, 56.5 in gauge: leading inner wheel L/V near 0.34", "[vehicle]") {
  simcar::Scenario s = sample(0);
  s.track.curve_deg = 10.0;
  s.wheel_rail.friction = 0.375;
  const simcar::Prepared b(s);
  const integrate::SteadyState st = integrate::solve_steady(b.model, b.start_inputs());
  model::Data d;
  model::evaluate(b.model, st.x, b.start_inputs(), d);
  const double inner = -d.wheelset[0].force_right / d.load_right[0];  // right rail is inner
  const double attack = units::rad_to_deg(d.local[model::axle_yaw_connection(0)]);
  std::printf(
      "10 deg, mu 0.375: leading inner wheel L/V %.3f (report ~0.34), outer %.3f, angle of attack %.2f deg "
      "(report 0.6)\n",
      inner, d.wheelset[0].force_left / d.load_left[0], attack);
  CHECK(inner == Approx(0.34).margin(0.04));
  CHECK(d.wheelset[0].flanging == 1);
}

TEST_CASE("steady curving is found from tangent to 20 deg, both frictions, either hand", "[vehicle]") {
  for (double mu : {0.375, 0.5})
    for (double curve : {0.0, 1.0, 2.0, 3.0, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0}) {
      std::array<double, 2> outer{};  // leading outer wheel force, right- and left-hand
      for (int hand = 0; hand < 2; ++hand) {
        simcar::Scenario s = sample(0);
        s.track.curve_deg = curve;
        s.track.curve_direction = hand == 0 ? simcar::track::CurveDirection::right : simcar::track::CurveDirection::left;
        s.wheel_rail.friction = mu;
        const simcar::Prepared b(s);
        const model::InputVector u = b.start_inputs();
        const integrate::SteadyState st = integrate::solve_steady(b.model, u);
        model::Data d;
        model::State xd;
        model::derivative(b.model, st.x, u, d, xd);
        INFO(curve << " deg " << simcar::name_of(s.track.curve_direction) << ", mu " << mu);
        CHECK(st.residual < 1e-6);
        CHECK(d.acceleration.cwiseAbs().maxCoeff() < 1e-3);  // at rest: in/s^2 or rad/s^2
        outer[hand] = hand == 0 ? d.wheelset[0].force_left : -d.wheelset[0].force_right;
      }
      INFO(curve << " deg, mu " << mu);
      CHECK(outer[0] == Approx(outer[1]).epsilon(1e-6).margin(1e-3));  // the two hands mirror
    }
}

TEST_CASE("mirror: a left-hand spiral with the default staggered joints mirrors the right-hand one", "[vehicle]") {
  // joints staggered from the outer rail (docs/track.md): with spirals, cusps on the outer rail
  // and low joints, the two hands are exact mirrors; reduced-lagged shows it to round-off
  simcar::Scenario right = sample(4);
  right.integrator = simcar::integrate::Integrator::reduced_lagged;
  right.track.crosslevel_cusp_in = 0.5;
  right.track.curve_start_ft = 20.0;
  right.track.spiral_in_ft = 150.0;
  simcar::Scenario left = right;
  left.track.curve_direction = simcar::track::CurveDirection::left;
  const History a = simulate(right), b = simulate(left);
  REQUIRE(a.x.size() == b.x.size());
  const double worst = largest_mirror_difference(a, b);
  std::printf("mirror on a spiral (reduced-lagged, staggered joints): largest state difference %.3g\n", worst);
  CHECK(worst < 1e-10);
}
