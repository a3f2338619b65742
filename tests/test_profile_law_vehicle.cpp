// Tests of the profile-based wheel/rail law in the vehicle (wheel_rail.law = "profile";
// model::wheelset_forces, run/run.hpp Prepared): the choice and its default, the centred car on
// tangent track, the mirror, steady curving against the approximate law and the equilibrium of
// the net axle forces, the model Jacobian, a run end to end, the integrator `auto` picks for
// each law, and bad profile files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "simcar/core/error.hpp"
#include "simcar/integrate/steady.hpp"
#include "simcar/model/vehicle.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/study.hpp"
#include "simcar/run/summary.hpp"

#include "jacobian_check.hpp"

using namespace simcar;

namespace {

Scenario with_law(std::vector<std::string> sets, const char* law = "profile") {
  sets.push_back(std::string("wheel_rail.law=") + law);
  return load_scenario("", sets);
}

// the mirror image of a wheelset state: y, psi and their rates change sign, the loads swap
wheelrail::WheelsetState mirrored(wheelrail::WheelsetState w) {
  w.y = -w.y;
  w.psi = -w.psi;
  w.y_dot = -w.y_dot;
  w.psi_dot = -w.psi_dot;
  std::swap(w.load_left, w.load_right);
  return w;
}

}  // namespace

TEST_CASE("wheel_rail.law: approximate by default, profile builds the contact table once", "[profile_law]") {
  const Prepared a(load_scenario("", {}));
  CHECK_FALSE(a.model.profile_law.has_value());
  const Prepared p(with_law({}));
  REQUIRE(p.model.profile_law.has_value());
  const contact::ContactTable& t = *p.model.profile_law->table;
  CHECK(t.setup().gauge_in == 56.5);  // track.gauge_min_in
  CHECK(t.setup().rail_cant == Approx(0.025));
  CHECK(t.wheel_source().find("wheel-aar1b-new.csv") != std::string::npos);
  CHECK(t.rail_source().find("rail-132re.csv") != std::string::npos);
  CHECK(p.model.profile_law->params.friction == 0.5);  // the scenario's wheel_rail.mu
  CHECK(p.model.profile_law->params.nominal_semi_clearance_in == p.car.nominal_semi_clearance);
  CHECK_THROWS_WITH(load_scenario("", {"wheel_rail.law=exact"}),
                    Catch::Matchers::Contains("wheel_rail.law") && Catch::Matchers::Contains("approximate, profile"));
}

TEST_CASE("profile law: the table reaches as far past the flange contact at a wide gauge", "[profile_law]") {
  // the flange touches about half the extra gauge further out; the rows must still cover the
  // climb up the flange (to where the wheel leaves the rail), as at the standard gauge
  const Prepared a(with_law({"track.perturbed_rail_lengths=0", "track.gauge_max_in=56.5"}));
  const Prepared b(with_law({"track.perturbed_rail_lengths=0", "track.gauge_min_in=58", "track.gauge_max_in=58"}));
  const contact::ContactTable& ta = *a.model.profile_law->table;
  const contact::ContactTable& tb = *b.model.profile_law->table;
  // 1.5 in more gauge: the flange touches up to half of it (0.75 in) further out, a little less
  // because the wheelset rolls on its coned treads as it shifts (the flange drops toward the
  // rail's gauge corner)
  CHECK(tb.flange_contact_y() > ta.flange_contact_y() + 0.7);
  CHECK(tb.flange_contact_y() < ta.flange_contact_y() + 0.75);
  const double beyond_a = ta.rows().back().axle_y - ta.flange_contact_y();
  const double beyond_b = tb.rows().back().axle_y - tb.flange_contact_y();
  CHECK(beyond_a > 0.2);
  CHECK(beyond_b == Approx(beyond_a).margin(0.02));
  // where the track widens (the sample run's cusps, 56.5 to 58 in) the wheel away from the
  // flange is looked up half the widening further out: with the flange at its rail's shift q
  // (the axle's y = q + d), the far wheel at y + d = q + 2 d (d = 0.75 in). At the flange's
  // first touch that is inside the rows now (it was held at the last row, 1.21 in, for a lookup
  // at 1.83 in)
  const Prepared c(with_law({}));
  CHECK(c.geometry.max_gauge() == Approx(58.0));
  const contact::ContactTable& tc = *c.model.profile_law->table;
  const double d = 0.5 * (c.geometry.max_gauge() - tc.setup().gauge_in);
  CHECK(ta.rows().back().axle_y < tc.flange_contact_y() + 2.0 * d);
  CHECK(tc.rows().back().axle_y > tc.flange_contact_y() + 2.0 * d);
}

TEST_CASE("profile law in the vehicle: on tangent track the centred car is in equilibrium", "[profile_law]") {
  const Prepared p(with_law({"track.curve_deg=0", "track.gauge_max_in=56.5"}));
  model::Data d;
  const model::State x = model::State::Zero();
  const model::InputVector u = p.start_inputs();
  model::evaluate(p.model, x, u, d);
  for (int i = 0; i < 4; ++i) {
    const auto& w = d.wheelset[static_cast<std::size_t>(i)];
    INFO("axle " << i + 1);
    // each wheel pushes its rail outward by its normal force's lateral part, V tan(contact
    // angle) with the contact angle of the 1:20 tread on the 1:40 canted rail, about 0.025-0.05
    CHECK(w.force_left > 0.01 * d.load_left[0]);
    CHECK(w.force_left < 0.06 * d.load_left[0]);
    CHECK(w.net_force() == Approx(0.0).margin(1e-6 * d.load_left[0]));
    CHECK(w.yaw_moment == Approx(0.0).margin(1e-3));
    CHECK(w.flanging == 0);
    CHECK(w.overlap_left < 0.0);
  }
  CHECK(d.acceleration.cwiseAbs().maxCoeff() < 1e-9);
  // and a short run stays there
  Scenario s = with_law({"track.curve_deg=0", "track.gauge_max_in=56.5", "track.perturbed_rail_lengths=1"});
  const RunResult r = run_scenario(s, {});
  CHECK(r.measures[0].peak < 1e-9);  // body roll, deg
  CHECK(r.final_state.cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("profile law in the vehicle: a mirrored state gives mirrored forces", "[profile_law]") {
  const Prepared p(with_law({"track.curve_deg=0", "track.gauge_max_in=56.5"}));
  const double v_static = p.model.derived.static_wheel_load;
  for (double y : {0.05, 0.2, 0.36, 0.45}) {
    wheelrail::WheelsetState w;
    w.y = y;
    w.psi = 0.004;
    w.y_dot = 0.3;
    w.psi_dot = -0.01;
    w.speed = p.speed;
    w.load_left = 1.1 * v_static;
    w.load_right = 0.9 * v_static;
    w.semi_clearance = p.car.nominal_semi_clearance;
    const wheelrail::WheelsetForces a = model::wheelset_forces(p.model, w);
    const wheelrail::WheelsetForces b = model::wheelset_forces(p.model, mirrored(w));
    INFO("y = " << y);
    const double tol = 1e-9 * v_static;
    CHECK(a.force_left == Approx(-b.force_right).margin(tol));
    CHECK(a.force_right == Approx(-b.force_left).margin(tol));
    CHECK(a.yaw_moment == Approx(-b.yaw_moment).margin(tol * 40.0));
    CHECK(a.flange_left == Approx(b.flange_right).margin(tol));
    CHECK(a.overlap_left == Approx(b.overlap_right).margin(1e-12));
    CHECK(a.flanging == -b.flanging);
  }
  // the whole model: a lateral offset of truck A and its mirror give mirrored accelerations
  model::State x = model::State::Zero();
  x[2 * model::truck_a_lateral] = 0.2;
  x[2 * model::truck_a_yaw] = 0.002;
  x[2 * model::body_lateral + 1] = 0.5;
  const model::State xm = -x;  // every state above is lateral
  model::Data da, db;
  const model::InputVector u = p.start_inputs();
  model::evaluate(p.model, x, u, da);
  model::evaluate(p.model, xm, u, db);
  for (int k : {model::body_lateral, model::body_yaw, model::truck_a_lateral, model::truck_a_yaw,
                model::truck_a_sideframe_yaw, model::truck_b_lateral, model::body_roll})
    CHECK(da.acceleration[k] == Approx(-db.acceleration[k]).margin(1e-9 * (1.0 + std::fabs(da.acceleration[k]))));
  CHECK(da.acceleration[model::body_vertical] ==
        Approx(db.acceleration[model::body_vertical])
            .margin(1e-9 * (1.0 + std::fabs(da.acceleration[model::body_vertical]))));
}

TEST_CASE("profile law in the vehicle: steady curving, both laws side by side", "[profile_law]") {
  // 5 deg curve, 15 mph, mu 0.5 (the sample). Compared: the lead axle's outer (left) wheel
  // force and the sum of the net axle forces. The sum is fixed by the car's lateral
  // equilibrium whatever the law: sum P = -(M_C + 4 (M_W + M_S)) g eps (the body's F_yC and the
  // trucks' F_GT, App. B.2), 0 at balance.
  for (double balance_mph : {15.0, 10.0}) {
    const std::vector<std::string> sets{"track.perturbed_rail_lengths=0", "track.gauge_max_in=56.5",
                                        "track.balance_speed_mph=" + std::to_string(balance_mph)};
    const Scenario sa = load_scenario("", sets), sp = with_law(sets);
    const auto a = steady_curving(sa), p = steady_curving(sp);
    const Prepared prep(sa);
    const VehicleParams& vp = prep.model.vehicle;
    const double eps = prep.start_inputs()[model::u_unbalance];
    const double expected = -(vp.body_mass + 4.0 * (vp.wheelset_mass + vp.sideframe_mass)) * vp.gravity * eps;
    double sum_a = 0, sum_p = 0;
    for (int i = 0; i < 4; ++i) {
      sum_a += a[static_cast<std::size_t>(i)].force_left + a[static_cast<std::size_t>(i)].force_right;
      sum_p += p[static_cast<std::size_t>(i)].force_left + p[static_cast<std::size_t>(i)].force_right;
    }
    std::printf(
        "steady curving 5 deg, balance %g mph: lead outer wheel %.0f lb (approximate) %.0f lb (profile); "
        "sum P %.0f / %.0f lb, expected %.0f lb\n",
        balance_mph, a[0].force_left, p[0].force_left, sum_a, sum_p, expected);
    INFO("balance " << balance_mph << " mph");
    CHECK(sum_a == Approx(expected).margin(20.0));
    CHECK(sum_p == Approx(expected).margin(20.0));
    // the same order: the profile law's lead outer wheel force within a factor 2 of the
    // approximate law's, and the lead axle flanging on the outer rail under both
    CHECK(p[0].force_left > 0.5 * a[0].force_left);
    CHECK(p[0].force_left < 2.0 * a[0].force_left);
    CHECK(p[0].lateral_in > 0.3);
  }
}

TEST_CASE("profile law in the vehicle: model::jacobian agrees with differences of the whole model", "[profile_law]") {
  const Prepared p(with_law({"track.perturbed_rail_lengths=0", "track.gauge_max_in=56.5"}));
  const model::InputVector u = p.start_inputs();
  // on the treads (the trailing axles) and in flange contact (the lead axle) of the steady curve,
  // perturbed
  const integrate::SteadyState steady = integrate::solve_steady(p.model, u);
  int checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    model::State x = steady.x;
    for (int i = 0; i < model::kStates; ++i) x[i] += (i % 2 == 0 ? 0.002 : 0.05) * std::sin(1.3 * i + trial);
    checked += testing::check_jacobian_columns(p.model, x, u, trial);
  }
  CHECK(checked >= 3 * model::kStates * 3 / 4);
}

TEST_CASE("profile law in the vehicle: the sample runs end to end", "[profile_law]") {
  // on both models: the default (auto: full-implicit) and the report's reduced model at its
  // adaptive step, the cheaper one there (its fixed 0.5 ms step runs too since the law is
  // continuous through the flange band, but costs 9 s CPU for these two rail lengths;
  // docs/contact.md)
  for (const char* integrator : {"auto", "reduced-newton"}) {
    INFO(integrator);
    const Scenario s =
        with_law({"track.perturbed_rail_lengths=2", "dt_s=0", std::string("integrator=") + integrator});
    const RunResult r = run_scenario(s, {});
    CHECK(r.final_state.allFinite());
    CHECK(r.stats.simulated_time > 0.0);
    // the lead outer wheel flanges in the 5 deg curve at mu 0.5
    CHECK(r.peak_axle1_left_force_lbf > 5000.0);
    for (const auto& m : r.measures) CHECK(std::isfinite(m.peak));
  }
}

TEST_CASE("integrator auto: reduced-newton under the approximate law, full-implicit under the profile law",
          "[profile_law]") {
  using integrate::Integrator;
  CHECK(load_scenario("", {}).integrator == Integrator::automatic);  // the default
  CHECK(integrator_of(load_scenario("", {})) == Integrator::reduced_newton);
  CHECK(integrator_of(with_law({})) == Integrator::full_implicit);
  CHECK(integrator_of(with_law({}, "approximate")) == Integrator::reduced_newton);
  CHECK(integrator_of(with_law({"integrator=reduced-newton"})) == Integrator::reduced_newton);  // as given
  CHECK(integrator_of(with_law({"integrator=full"})) == Integrator::full);
  CHECK(integrate::resolve(Integrator::reduced_lagged, true) == Integrator::reduced_lagged);

  // under the approximate law auto is reduced-newton, step for step
  const std::vector<std::string> shortRun{"track.perturbed_rail_lengths=1", "track.lead_in_rail_lengths=1"};
  Scenario given = load_scenario("", shortRun);
  given.integrator = Integrator::reduced_newton;
  const RunResult a = run_scenario(load_scenario("", shortRun), {});
  const RunResult r = run_scenario(given, {});
  CHECK(a.stats.steps == r.stats.steps);
  CHECK(a.stats.evaluations == r.stats.evaluations);
  CHECK(a.final_state == r.final_state);
  CHECK(a.peak_axle1_left_force_lbf == r.peak_axle1_left_force_lbf);

  // summary.json names the integrator that ran; the scenario as run keeps "auto"
  RunSummary summary;
  summary.scenario = with_law({});
  const nlohmann::json j = nlohmann::json::parse(summary_json_text(summary));
  CHECK(j.at("integrator") == "full-implicit");
  CHECK(j.at("scenario").at("integrator") == "auto");

  // a fixed step is not silently dropped: auto under the profile law takes only dt_s = 0
  CHECK_THROWS_AS(integrator_of(with_law({"dt_s=0.0005"})), InputError);
  CHECK(integrator_of(with_law({"dt_s=0.0005", "integrator=reduced-newton"})) == Integrator::reduced_newton);
  CHECK(integrator_of(load_scenario("", {"dt_s=0.0005"})) == Integrator::reduced_newton);
  try {
    (void)run_scenario(with_law({"dt_s=0.0005", "track.perturbed_rail_lengths=1"}), {});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "dt_s");
    CHECK_THAT(e.what(), Catch::Matchers::Contains("0.0005") && Catch::Matchers::Contains("reduced-newton") &&
                             Catch::Matchers::Contains("auto"));
  }
}

TEST_CASE("profile law under auto: a flange strike converges with the tolerance", "[profile_law]") {
  // the 5 deg curve, 75 ft sinusoid at 2.0 in, 25 mph, mu 0.5 (between the two laws'
  // sinusoid limits, docs/contact.md "Both laws compared"), four rail lengths: the lead outer
  // wheel strikes its flange. With massless trucks (reduced-newton) the strike is a relaxation
  // cycle that does not converge with the step; auto takes the full model, whose peak force
  // converges (measured: 31,817, 31,848, 31,851 lb at 1e-3, 1e-4, 1e-5) with no fallback steps
  const std::string scenario = std::string(SIMCAR_SOURCE_DIR) + "/examples/scenarios/report/sample.json";
  const std::vector<std::string> strike{
      "readings.body_roll_inertia=centerplate", "track.curve_deg=5",  "track.gauge_min_in=57.75",
      "track.gauge_max_in=57.75",               "track.sine_wavelength_ft=75", "speed_mph=25",
      "wheel_rail.mu=0.5",                      "track.balance_speed_mph=25",  "track.sine_double_amplitude_in=2.0",
      "wheel_rail.law=profile",                 "track.perturbed_rail_lengths=4", "run_out_ft=0"};
  auto peak = [&](const char* tolerance) {
    std::vector<std::string> sets = strike;
    sets.push_back(std::string("tolerance=") + tolerance);
    const Scenario s = load_scenario(scenario, sets);
    REQUIRE(integrator_of(s) == integrate::Integrator::full_implicit);
    const RunResult r = run_scenario(s, {});
    CHECK(r.stats.fallback_steps == 0);
    CHECK_FALSE(r.stats.derailment.occurred);
    return r.peak_axle1_left_force_lbf;
  };
  const double coarse = peak("1e-3"), fine = peak("1e-5");
  CHECK(fine > 25000.0);  // a flange strike
  CHECK(coarse == Approx(fine).epsilon(0.01));
}

TEST_CASE("profile law: a bad profile file is an InputError naming the field and the file", "[profile_law]") {
  try {
    const Prepared p(with_law({"wheel_rail.wheel_profile_file=/nonexistent/wheel.csv"}));
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "wheel_rail.wheel_profile_file");
    CHECK_THAT(e.what(),
               Catch::Matchers::Contains("/nonexistent/wheel.csv") && Catch::Matchers::Contains("cannot open"));
  }
  // a rail in millimetres: the loader's check, with the file and line, under the field's name
  const std::string file = (std::filesystem::temp_directory_path() / "simcar_test_rail_mm.csv").string();
  {
    std::ofstream o(file);
    o << "y_in,z_in\n";
    for (int i = -30; i <= 30; ++i) o << 1.0 * i << ',' << -0.01 * i * i << '\n';
  }
  try {
    const Prepared p(with_law({"wheel_rail.rail_profile_file=" + file}));
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "wheel_rail.rail_profile_file");
    CHECK_THAT(e.what(), Catch::Matchers::Contains(file + ":"));
  }
  std::filesystem::remove(file);
  // rails that yield are the approximate law's
  CHECK_THROWS_WITH(Prepared(with_law({"wheel_rail.rail_restraint_slope_in_per_kip=0.067"})),
                    Catch::Matchers::Contains("wheel_rail.rail_restraint_slope_in_per_kip"));
}

TEST_CASE("profile files are resolved relative to the scenario file", "[profile_law]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "simcar_test_profile_scenario";
  std::filesystem::create_directories(dir);
  const std::string scenario = (dir / "s.json").string();
  {
    std::ofstream o(scenario);
    o << R"({"wheel_rail": {"law": "profile", "wheel_profile_file": "w.csv"}})";
  }
  const Scenario s = load_scenario(scenario, {});
  CHECK(s.wheel_rail_law.law == WheelRailLaw::profile);
  CHECK(s.wheel_rail_law.wheel_profile_file == (dir / "w.csv").string());
  CHECK(s.wheel_rail_law.rail_profile_file.empty());
  std::filesystem::remove_all(dir);
}
