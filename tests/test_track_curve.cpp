// Tests of the varying design (spirals) and the new inputs of track/inputs.hpp: the chord
// geometry against model/vehicle.cpp's input matrices for a constant curve, its closed form in
// a spiral, every new rate against a difference in time, and the mirror of a left-hand curve.
#include <catch2/catch.hpp>

#include <cmath>

#include "simcar/integrate/simulate.hpp"
#include "simcar/integrate/steady.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/study.hpp"
#include "simcar/model/vehicle.hpp"
#include "simcar/track/inputs.hpp"

using namespace simcar;
using namespace simcar::track;

namespace {
constexpr double kRail = 39.0 * 12.0;

const CarGeometry& car() {
  static const CarGeometry c = CarGeometry::of(VehicleParams{}, WheelRailParams{}, TrackSpec{});
  return c;
}

// tangent, a 300 ft spiral into a 6 deg curve with 4 in, 600 ft of curve, a 200 ft spiral out
TrackSpec spiral_track(CurveDirection dir) {
  TrackSpec ts;
  ts.curve_deg = 6.0;
  ts.direction = dir;
  ts.superelevation = 4.0;
  ts.curve_start = units::ft_to_in(100.0);
  ts.spiral_in = units::ft_to_in(300.0);
  ts.curve_length = units::ft_to_in(600.0);
  ts.spiral_out = units::ft_to_in(200.0);
  return ts;
}
}  // namespace

TEST_CASE("constant curve: the chord geometry is the model's -a kappa X_T, -(X_T + a) kappa and A^2/2R terms",
          "[track][curve]") {
  const VehicleParams vp;
  const WheelRailParams wp;
  TrackSpec ts;
  ts.curve_deg = 7.0;
  ts.direction = CurveDirection::left;
  ts.superelevation = 1.5;
  ts.segments = {{2 * kRail, 0, 0, 0, 0, 0}, {20 * kRail, 1.0, 0.5, 0.3, 0.3, 2.0}};
  const Geometry g(ts);
  REQUIRE(g.design_constant());
  const double v = 300.0;
  const model::Model m = model::make_model(vp, wp, v, car().nominal_semi_clearance);
  const double kappa = g.curvature(), a = vp.half_wheelbase, lt = vp.truck_semi_spacing;
  for (double s : {3.0 * kRail + 17.0, 7.0 * kRail + 200.0}) {
    const Inputs in = inputs_at(g, car(), s, v);
    const model::InputVector u = integrate::input_vector(in);
    const double xt[4] = {lt, lt, -lt, -lt}, ai[4] = {a, -a, a, -a};
    for (int i = 0; i < 4; ++i) {
      const AxleInput& ax = in.axle[i];
      INFO("axle " << i + 1);
      CHECK(ax.chord_offset == Approx(kappa * (ai[i] * xt[i] + 0.5 * a * a)).epsilon(1e-14));
      CHECK(ax.chord_heading == Approx(kappa * (xt[i] + ai[i])).epsilon(1e-14));
      CHECK(ax.curvature == kappa);
      // the model's track part of y_i and psi_i (P u) is minus the track's position and heading
      const int lat = model::axle_lateral_connection(i), yaw = model::axle_yaw_connection(i);
      CHECK(m.input_position.row(lat).dot(u) == Approx(-(ax.chord_offset + ax.lateral_perturbation)).epsilon(1e-12));
      CHECK(m.input_position.row(yaw).dot(u) == Approx(-ax.chord_heading).epsilon(1e-12));
      // and the v/R of its yaw rate is the chord's rotation
      CHECK(m.input_rate.row(yaw).dot(u) == Approx(in.chord_yaw_rate).epsilon(1e-12));
      CHECK(ax.chord_offset_rate == 0.0);
      CHECK(ax.chord_heading_rate == 0.0);
    }
    CHECK(in.chord_yaw_rate == Approx(v * kappa).epsilon(1e-15));
    CHECK(in.body_unbalance == in.unbalance);
    CHECK(in.truck[0].unbalance == in.unbalance);
    CHECK(in.truck[1].cant_roll == 0.0);
    CHECK(in.body_cant == Approx(-1.5 / 58.0));  // left-hand: the right rail is up
  }
  // the general sweep gives the same as the closed forms: a spiral far away makes it general
  TrackSpec far = ts;
  far.curve_length = 1e7;
  far.spiral_out = 1e3;
  const Geometry h(far);
  REQUIRE_FALSE(h.design_constant());
  for (double s : {3.0 * kRail + 17.0, 7.0 * kRail + 200.0}) {
    const Inputs a1 = inputs_at(g, car(), s, v), b1 = inputs_at(h, car(), s, v);
    CHECK(b1.unbalance == Approx(a1.unbalance).epsilon(1e-13));
    CHECK(b1.curvature == a1.curvature);
    CHECK(b1.chord_yaw_rate == Approx(a1.chord_yaw_rate).epsilon(1e-12));
    for (int i = 0; i < 4; ++i) {
      CHECK(b1.axle[i].alignment == Approx(a1.axle[i].alignment).epsilon(1e-10));
      CHECK(b1.axle[i].chord_offset == Approx(a1.axle[i].chord_offset).epsilon(1e-10));
      CHECK(b1.axle[i].chord_heading == Approx(a1.axle[i].chord_heading).epsilon(1e-10));
    }
  }
}

TEST_CASE("spirals: linear ramps of curvature and superelevation, the layout's length", "[track][curve]") {
  const Geometry g(spiral_track(CurveDirection::right));
  const double k6 = -units::curvature_per_in(6.0);  // right-hand
  const auto at = [&](double ft) { return g.design_at(units::ft_to_in(ft)); };
  CHECK(at(50.0).curvature == 0.0);
  CHECK(at(100.0).curvature == 0.0);
  CHECK(at(250.0).curvature == Approx(0.5 * k6));
  CHECK(at(250.0).cant == Approx(2.0));  // the left rail is the outer one
  CHECK(at(250.0).curvature_slope == Approx(k6 / units::ft_to_in(300.0)));
  CHECK(at(250.0).cant_slope == Approx(4.0 / units::ft_to_in(300.0)));
  CHECK(at(700.0).curvature == Approx(k6));
  CHECK(at(700.0).cant == 4.0);
  CHECK(at(1100.0).curvature == Approx(0.5 * k6));
  CHECK(at(1300.0).curvature == 0.0);
  CHECK(g.length() == Approx(units::ft_to_in(1200.0)));
  // the heading and offset integrate the ramp: over the whole entry spiral from its start,
  // heading = kappa L/2 and offset = kappa L^2/6
  const double st[2] = {units::ft_to_in(100.0), units::ft_to_in(400.0)};
  DesignState d[2];
  g.design_at(st, 2, d);
  const double ls = units::ft_to_in(300.0);
  CHECK(d[1].heading == Approx(k6 * ls / 2));
  CHECK(d[1].offset == Approx(k6 * ls * ls / 6));
  // layout errors
  TrackSpec bad = spiral_track(CurveDirection::right);
  bad.curve_start = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(Geometry(bad), Catch::Contains("track.spiral_in") && Catch::Contains("curve_start"));
  bad = spiral_track(CurveDirection::right);
  bad.curve_length = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(Geometry(bad), Catch::Contains("track.spiral_out") && Catch::Contains("curve_length"));
  bad = spiral_track(CurveDirection::right);
  bad.spiral_in = -5.0;
  CHECK_THROWS_WITH(Geometry(bad), Catch::Contains("track.spiral_in"));
  bad = spiral_track(CurveDirection::right);
  bad.curve_start = -10.0;
  CHECK_THROWS_WITH(Geometry(bad), Catch::Contains("track.curve_start"));
}

TEST_CASE("spiral: chord offset and heading in closed form, unbalance and cant roll per truck", "[track][curve]") {
  const Geometry g(spiral_track(CurveDirection::right));
  const double v = 264.0, a = car().half_wheelbase, lt = car().truck_semi_spacing;
  // the whole car inside the entry spiral: kappa = kappa_C + c x, F = kappa_C x^2/2 + c x^3/6
  // about the body centre, so chord offset = (x^2 - L_T^2)(kappa_C/2 + c x/6) and
  // heading = kappa_C x + c x^2/2 - c L_T^2/6
  const double s = units::ft_to_in(300.0);
  const Inputs in = inputs_at(g, car(), s, v);
  const double c = -units::curvature_per_in(6.0) / units::ft_to_in(300.0);
  const double kc = g.design_at(s - a - lt).curvature;
  CHECK(in.curvature == kc);
  const double x[4] = {lt + a, lt - a, -lt + a, -lt - a};
  for (int i = 0; i < 4; ++i) {
    INFO("axle " << i + 1);
    CHECK(in.axle[i].chord_offset == Approx((x[i] * x[i] - lt * lt) * (kc / 2 + c * x[i] / 6)).epsilon(1e-10));
    CHECK(in.axle[i].chord_heading == Approx(kc * x[i] + c * x[i] * x[i] / 2 - c * lt * lt / 6).epsilon(1e-10));
    CHECK(in.axle[i].curvature == Approx(kc + c * x[i]).epsilon(1e-12));
    CHECK(in.axle[i].curvature_rate == Approx(v * c).epsilon(1e-12));
    // the chord turns at v kappa_i - d(heading_i)/dt, the same for every axle
    CHECK(v * in.axle[i].curvature - in.axle[i].chord_heading_rate == Approx(in.chord_yaw_rate).epsilon(1e-10));
  }
  const double gv = car().gravity;
  for (int t = 0; t < 2; ++t) {
    const double xt = t == 0 ? lt : -lt;
    const double kt = kc + c * xt, et = 4.0 * kt / -units::curvature_per_in(6.0);
    CHECK(in.truck[t].unbalance == Approx(v * v * kt / gv + et / 58.0).epsilon(1e-10));
    CHECK(in.truck[t].cant_roll == Approx((et - 4.0 * kc / -units::curvature_per_in(6.0)) / 58.0).epsilon(1e-10));
  }
  CHECK(in.truck[0].cant_roll > 0.0);  // truck A further into the spiral: its outer (left) rail higher
  CHECK(in.body_unbalance == in.unbalance);
  CHECK(in.body_cant == Approx(4.0 * kc / -units::curvature_per_in(6.0) / 58.0).epsilon(1e-12));
}

TEST_CASE("spiral: every rate is the exact time derivative (against central differences)", "[track][curve]") {
  TrackSpec ts = spiral_track(CurveDirection::right);
  ts.segments = {{kRail, 0, 0, 0, 0, 0}, {30 * kRail, 1.2, 0.4, 0.5, 0.5, 1.5}};
  const Geometry g(ts);
  const double v = 352.0, dt = 1e-6;
  // inside the spirals, in the curve, and with the car across a spiral's end (the ramp's
  // slope jumps at the knot; no station lies within v dt of one)
  for (double ft : {160.0, 300.0, 420.0, 700.0, 1050.0, 1120.0}) {
    const double s = units::ft_to_in(ft) + 7.3;
    const Inputs m = inputs_at(g, car(), s, v), a = inputs_at(g, car(), s - v * dt, v),
                 b = inputs_at(g, car(), s + v * dt, v);
    const auto d = [&](double ya, double yb) { return (yb - ya) / (2 * dt); };
    INFO("at " << ft << " ft");
    CHECK(m.body_unbalance_rate == Approx(d(a.body_unbalance, b.body_unbalance)).epsilon(1e-5).margin(1e-11));
    CHECK(m.body_cant_rate == Approx(d(a.body_cant, b.body_cant)).epsilon(1e-5).margin(1e-11));
    for (int t = 0; t < 2; ++t) {
      CHECK(m.truck[t].unbalance_rate ==
            Approx(d(a.truck[t].unbalance, b.truck[t].unbalance)).epsilon(1e-5).margin(1e-11));
      CHECK(m.truck[t].cant_roll_rate ==
            Approx(d(a.truck[t].cant_roll, b.truck[t].cant_roll)).epsilon(1e-5).margin(1e-11));
      CHECK(m.truck[t].roll_rate == Approx(d(a.truck[t].roll, b.truck[t].roll)).epsilon(1e-5).margin(1e-9));
    }
    for (int i = 0; i < 4; ++i) {
      const AxleInput &x = m.axle[i], &xa = a.axle[i], &xb = b.axle[i];
      CHECK(x.chord_offset_rate == Approx(d(xa.chord_offset, xb.chord_offset)).epsilon(1e-5).margin(1e-9));
      CHECK(x.chord_heading_rate == Approx(d(xa.chord_heading, xb.chord_heading)).epsilon(1e-5).margin(1e-11));
      CHECK(x.curvature_rate == Approx(d(xa.curvature, xb.curvature)).epsilon(1e-5).margin(1e-13));
      CHECK(x.alignment_rate == Approx(d(xa.alignment, xb.alignment)).epsilon(1e-5).margin(1e-8));
      CHECK(x.lateral_perturbation_rate ==
            Approx(d(xa.lateral_perturbation, xb.lateral_perturbation)).epsilon(1e-5).margin(1e-8));
      CHECK(x.gauge_change_rate == Approx(d(xa.gauge_change, xb.gauge_change)).epsilon(1e-5).margin(1e-8));
    }
  }
}

TEST_CASE("a left-hand curve is the exact mirror of a right-hand one, joints staggered from the outer rail",
          "[track][curve]") {
  TrackSpec right = spiral_track(CurveDirection::right);
  right.segments = {{2 * kRail, 0, 0, 0, 0, 0}, {25 * kRail, 1.5, 0.25, 0.6, 0.2, 0}};
  TrackSpec left = spiral_track(CurveDirection::left);
  left.segments = {{2 * kRail, 0, 0, 0, 0, 0}, {25 * kRail, 0.25, 1.5, 0.2, 0.6, 0}};
  const Geometry gr(right), gl(left);
  // the outer rail's joints at k L in both hands
  CHECK(gr.joint_offset(true) == 0.0);
  CHECK(gr.joint_offset(false) == 0.5 * kRail);
  CHECK(gl.joint_offset(false) == 0.0);
  CHECK(gl.joint_offset(true) == 0.5 * kRail);
  CHECK(gl.rails_at(4 * kRail).y_right == Approx(-1.5).epsilon(1e-12));
  CHECK(gr.rails_at(4 * kRail).y_left == Approx(1.5).epsilon(1e-12));
  // tangent keeps today's layout: the left rail at k L
  CHECK(Geometry(TrackSpec{}).joint_offset(true) == 0.0);
  TrackSpec tangent_left;
  tangent_left.direction = CurveDirection::left;
  CHECK(Geometry(tangent_left).joint_offset(true) == 0.0);
  const double v = 300.0;
  for (double s = 100.0; s < 27 * kRail; s += 211.7) {
    const Inputs r = inputs_at(gr, car(), s, v), l = inputs_at(gl, car(), s, v);
    INFO("s = " << s);
    const auto mirror = [](double a, double b) { return a == Approx(-b).epsilon(1e-13).margin(1e-15); };
    const auto same = [](double a, double b) { return a == Approx(b).epsilon(1e-13).margin(1e-15); };
    CHECK(mirror(l.unbalance, r.unbalance));
    CHECK(mirror(l.curvature, r.curvature));
    CHECK(mirror(l.rail_speed_difference, r.rail_speed_difference));
    CHECK(mirror(l.truck_yaw, r.truck_yaw));
    CHECK(mirror(l.chord_yaw_rate, r.chord_yaw_rate));
    CHECK(mirror(l.body_cant, r.body_cant));
    for (int i = 0; i < 4; ++i) {
      CHECK(mirror(l.axle[i].alignment, r.axle[i].alignment));
      CHECK(mirror(l.axle[i].alignment_rate, r.axle[i].alignment_rate));
      CHECK(mirror(l.axle[i].chord_offset, r.axle[i].chord_offset));
      CHECK(mirror(l.axle[i].chord_heading, r.axle[i].chord_heading));
      CHECK(mirror(l.axle[i].chord_heading_rate, r.axle[i].chord_heading_rate));
      CHECK(mirror(l.axle[i].curvature, r.axle[i].curvature));
      CHECK(same(l.axle[i].gauge_change, r.axle[i].gauge_change));
      CHECK(same(l.axle[i].gauge_change_rate, r.axle[i].gauge_change_rate));
      CHECK(same(l.axle[i].semi_clearance, r.axle[i].semi_clearance));
      CHECK(mirror(l.axle[i].rails.y_left, r.axle[i].rails.y_right));
      CHECK(same(l.axle[i].rails.z_left, r.axle[i].rails.z_right));
    }
    for (int t = 0; t < 2; ++t) {
      CHECK(same(l.truck[t].heave, r.truck[t].heave));
      CHECK(mirror(l.truck[t].roll, r.truck[t].roll));
      CHECK(mirror(l.truck[t].roll_rate, r.truck[t].roll_rate));
      CHECK(mirror(l.truck[t].unbalance, r.truck[t].unbalance));
      CHECK(mirror(l.truck[t].cant_roll, r.truck[t].cant_roll));
    }
  }
}

TEST_CASE("a scenario on a geometry file: the report's sample run as a file gives the analytic run's peaks",
          "[track][curve][file]") {
  const std::string file = std::string(SIMCAR_SOURCE_DIR) + "/examples/investigation/sample-run.csv";
  const simcar::RunResult analytic = simcar::run_scenario(simcar::load_scenario("", {}), {});
  const simcar::RunResult measured = simcar::run_scenario(
      simcar::parse_scenario(R"({"name": "f", "description": "f", "track": {"geometry_file": ")" + file + R"("}})", "t", {}),
      {});
  // within 1 %: the file samples the joint shape every 0.25 ft and interpolates it (C1 Hermite)
  CHECK(measured.peak_axle1_left_force_lbf == Approx(analytic.peak_axle1_left_force_lbf).epsilon(0.01));
  for (int k = 0; k < output::kMeasures; ++k) {
    INFO(analytic.measures[k].name);
    CHECK(measured.measures[k].peak == Approx(analytic.measures[k].peak).epsilon(0.02).margin(0.01));
  }
  // a file and an analytic layout together: an error naming both fields
  CHECK_THROWS_WITH(simcar::parse_scenario(R"({"track": {"geometry_file": "x.csv", "curve_deg": 3}})", "t.json", {}),
                    Catch::Contains("track.geometry_file") && Catch::Contains("track.curve_deg"));
}

TEST_CASE("a long spiral at low speed: the car curves quasi-statically, as in a constant curve of the local "
          "curvature and cant",
          "[track][curve][spiral]") {
  // 0 to 5 deg over 2,000 ft from 200 ft on, balanced at 15 mph (the cant ramps with it), 12 mph
  simcar::Scenario s = simcar::load_scenario("", {"speed_mph=12", "track.gauge_max_in=56.5", "track.lead_in_rail_lengths=0",
                                          "track.perturbed_rail_lengths=60", "track.curve_start_ft=200",
                                          "track.spiral_in_ft=2000"});
  const simcar::Prepared p(s);
  integrate::Settings set;
  set.dt = s.dt_s;
  integrate::SteadyState st = integrate::solve_steady(p.model, p.start_inputs());
  // the lead axle's outer force and angle of attack when the body centre is at mid-spiral
  const double mid_in = units::ft_to_in(200.0 + 1000.0) + p.model.vehicle.half_wheelbase + p.model.vehicle.truck_semi_spacing;
  double force = 0, attack = 0;
  const double duration = (mid_in + 1.0) / p.speed;
  integrate::simulate(p.model, p.course(), set, duration, st.x, [&](const integrate::Sample& smp) {
    if (smp.distance <= mid_in) {
      force = smp.data.wheelset[0].force_left;
      attack = smp.data.local[model::axle_yaw_connection(0)];
    }
  });
  // hand check: the constant curve of the curvature and cant at the leading truck's centre, L_T
  // ahead of mid-spiral (the leading axle's forces follow its own truck): 2.5 deg plus the
  // spiral's 5/2000 deg per ft over L_T, with the balance cant in proportion
  const double at_truck = 2.5 + 5.0 / 2000.0 * units::in_to_ft(p.model.vehicle.truck_semi_spacing);
  const double cant =
      track::balance_superelevation(5.0, units::mph_to_in_s(15.0), 58.0, s.vehicle.gravity) * at_truck / 5.0;
  simcar::Scenario c = simcar::load_scenario("", {"speed_mph=12", "track.gauge_max_in=56.5",
                                          "track.curve_deg=" + std::to_string(at_truck),
                                          "track.superelevation_in=" + std::to_string(cant),
                                          "track.perturbed_rail_lengths=0"});
  const auto steady = simcar::steady_curving(c);
  INFO("spiral: " << force << " lb, " << attack << " rad; constant curve: " << steady[0].force_left << " lb, "
                  << units::deg_to_rad(steady[0].angle_of_attack_deg) << " rad");
  CHECK(force == Approx(steady[0].force_left).epsilon(0.03));
  CHECK(attack == Approx(units::deg_to_rad(steady[0].angle_of_attack_deg)).epsilon(0.03));
}

TEST_CASE("a curve entered and left without a spiral: the adaptive step crosses the jumps as the fixed step does",
          "[track][curve]") {
  // curvature and cant step at the curve's ends, and the massless trucks' equations with them:
  // TR-BDF2 stepping on across the body centre's jump diverged (bolster roll past 0.5 rad at
  // 123 ft). The steps now end where each curving station passes a knot, and the fixed-step
  // scheme takes the car over the jump (simulate.cpp, run_adaptive)
  const std::vector<std::string> abrupt = {"track.gauge_max_in=56.5", "track.curve_start_ft=100",
                                           "track.curve_length_ft=200"};
  auto fixed_step = abrupt;
  fixed_step.push_back("dt_s=0.0005");
  const RunResult adaptive = run_scenario(load_scenario("", abrupt), {});
  const RunResult fixed = run_scenario(load_scenario("", fixed_step), {});
  CHECK(adaptive.stats.fallback_steps > 0);
  CHECK(adaptive.peak_axle1_left_force_lbf == Approx(fixed.peak_axle1_left_force_lbf).epsilon(0.01));
}
