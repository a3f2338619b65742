// Tests of the safe envelope (run/envelope.hpp): the verdict arithmetic against hand values,
// the option parsers and their errors, the class allowances against the 49 CFR 213 tables, and
// the envelope's logic on a cheap fake probe whose limit is known by construction (the least
// over the speeds, the speeds a class allows, resume).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "simcar/core/bisect.hpp"
#include "simcar/core/error.hpp"
#include "simcar/run/envelope.hpp"
#include "simcar/track/part213.hpp"

using namespace simcar;
namespace fs = std::filesystem;

TEST_CASE("bisect: the bracket every search narrows, either way round, and always ending", "[envelope][bisect]") {
  int calls = 0;
  const auto below = [&](double x) { return ++calls, x < 0.3; };
  const auto [lo, hi] = bisect(0.0, 1.0, 1e-3, below);
  CHECK(lo < 0.3);
  CHECK(hi >= 0.3);
  CHECK(hi - lo <= 1e-3);
  CHECK(hi - lo > 0.5e-3);  // stopped at the first width within the tolerance: 2^-10
  CHECK(calls == 10);
  // reversed: the predicate holds at lo = 1
  const auto [lo2, hi2] = bisect(1.0, 0.0, 1e-3, [](double x) { return x > 0.3; });
  CHECK(lo2 > 0.3);
  CHECK(hi2 <= 0.3);
  CHECK(lo2 - hi2 <= 1e-3);
  // a zero tolerance ends on the count
  calls = 0;
  bisect(0.0, 1.0, 0.0, below, 25);
  CHECK(calls == 25);
  // the tolerance's floor: 1e-9 of the range's larger end, at least 1e-9
  CHECK(bisect_tolerance(0.0, -2.0, 1e12) == Approx(1e3));
  CHECK(bisect_tolerance(0.0, 0.0, 0.5) == Approx(1e-9));
  CHECK(bisect_tolerance(0.01, 0.0, 0.5) == 0.01);
}

TEST_CASE("class_verdict: keeps, does not keep, undecided, with the margin as limit - allowance", "[envelope]") {
  // bracketed: limit = midpoint 57.625; the class allows 57.5 -> keeps by 0.125
  ClassVerdict v = class_verdict(57.6, 57.65, 57.5);
  CHECK(v.verdict == "keeps");
  CHECK(*v.margin == Approx(0.125));
  CHECK_FALSE(v.margin_at_least);
  // the car trips at 57.25, the class allows 57.75: limit 57.225, short by 0.525
  v = class_verdict(57.2, 57.25, 57.75);
  CHECK(v.verdict == "does_not_keep");
  CHECK(*v.margin == Approx(-0.525));
  // the allowance inside the bracket: undecided, margin +0.005
  v = class_verdict(57.48, 57.53, 57.5);
  CHECK(v.verdict == "undecided");
  CHECK(*v.margin == Approx(0.005));
  // exactly at the safe end: keeps (the car was run there without a trip)
  CHECK(class_verdict(57.5, 57.55, 57.5).verdict == "keeps");
  // exactly at the tripping end: does not keep
  CHECK(class_verdict(57.45, 57.5, 57.5).verdict == "does_not_keep");
  // tripped at the range's start 56.5, the class allows 58: short by at least 1.5
  v = class_verdict(std::nullopt, 56.5, 58.0);
  CHECK(v.verdict == "does_not_keep");
  CHECK(*v.margin == Approx(-1.5));
  // nothing tripped up to 60: keeps with a margin of at least 2
  v = class_verdict(60.0, std::nullopt, 58.0);
  CHECK(v.verdict == "keeps");
  CHECK(*v.margin == Approx(2.0));
  CHECK(v.margin_at_least);
  // the class allowed everything searched (at least 6 in) and the car is safe to 6: undecided
  CHECK(class_verdict(6.0, std::nullopt, 6.0, true).verdict == "undecided");
  // ... but a car that trips at 1.2 is not kept by a class that allows at least 6
  CHECK(class_verdict(1.15, 1.2, 6.0, true).verdict == "does_not_keep");
  // no allowance (the bare track is outside the class)
  CHECK(class_verdict(57.6, 57.65, std::nullopt).verdict == "not_applicable");
}

TEST_CASE("49 CFR 213.9(a) freight speeds by class", "[envelope]") {
  CHECK(class_max_freight_speed_mph(1) == 10);
  CHECK(class_max_freight_speed_mph(2) == 25);
  CHECK(class_max_freight_speed_mph(3) == 40);
  CHECK(class_max_freight_speed_mph(4) == 60);
  CHECK(class_max_freight_speed_mph(5) == 80);
  CHECK_THROWS_AS(class_max_freight_speed_mph(6), InputError);
}

TEST_CASE("envelope options: ranges and lists, and their errors naming the option", "[envelope]") {
  CHECK(parse_speed_range("10:25:5") == std::vector<double>{10, 15, 20, 25});
  CHECK(parse_speed_range("10:12") == std::vector<double>{10, 11, 12});
  CHECK(parse_speed_range("15") == std::vector<double>{15});
  CHECK(parse_speed_range("10:11:0.5") == std::vector<double>{10, 10.5, 11});
  for (const char* bad : {"0:10", "10:90", "25:10", "a:b", "10:25:0", "10:25:", "10:25:1:2", "", ":"})
    CHECK_THROWS_WITH(parse_speed_range(bad), Catch::Contains("--speeds") && Catch::Contains("1 <= A <= B <= 80"));
  CHECK(parse_number_list("0,5,10", "--curves", 0, 30, "deg") == std::vector<double>{0, 5, 10});
  for (const char* bad : {"0,,5", "5,", "x", "31", "-1"})
    CHECK_THROWS_WITH(parse_number_list(bad, "--curves", 0, 30, "deg"),
                      Catch::Contains("--curves") && Catch::Contains("0 to 30 deg"));
  CHECK(parse_name_list("gauge,sinusoid:50", "--vars") == std::vector<std::string>{"gauge", "sinusoid:50"});
  CHECK_THROWS_WITH(parse_name_list("gauge,", "--vars"), Catch::Contains("--vars"));
}

TEST_CASE("envelope spec: unknown names and out-of-range values are InputErrors naming the option", "[envelope]") {
  EnvelopeSpec s;
  s.speeds_mph = {15};
  s.curves_deg = {5};
  s.variables = {"gauge"};
  s.criteria = {"wheel_l_over_v"};
  CHECK_NOTHROW(validate_envelope_spec(s));
  EnvelopeSpec b = s;
  b.variables = {"gage"};
  CHECK_THROWS_WITH(validate_envelope_spec(b),
                    Catch::Contains("--vars") && Catch::Contains("gage") && Catch::Contains("crosslevel"));
  b = s;
  b.variables = {"sinusoid:0"};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--vars") && Catch::Contains("1 to 1000"));
  b = s;
  b.criteria = {"nadal"};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--criteria") && Catch::Contains("nadal") &&
                                                   Catch::Contains("min_wheel_load") &&
                                                   Catch::Contains("wheel_drop_with_rail_deflection"));
  b = s;
  b.speeds_mph = {90};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--speeds") && Catch::Contains("1-80"));
  b = s;
  b.curves_deg = {40};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--curves"));
  b = s;
  b.curves_deg = {5, 5};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--curves") && Catch::Contains("named twice"));
  b = s;
  b.speeds_mph = {15, 15};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("--speeds") && Catch::Contains("named twice"));
  b = s;
  b.variables = {"gauge", "gauge"};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("named twice"));
  b = s;
  b.set = {{"track.nope", "1"}};
  CHECK_THROWS_WITH(validate_envelope_spec(b), Catch::Contains("track.nope"));
}

TEST_CASE("envelope variables set the scenario's fields; alignment moves both rails at constant gauge", "[envelope]") {
  const Scenario base = load_scenario("", {});  // the sample: 5 deg right, cusps 56.5-58.0
  const EnvelopeVariable g = envelope_variable("gauge", base);
  CHECK(g.from == 56.5);
  CHECK(g.to == 59.5);
  const auto sets = envelope_sets(g, 57.25, base);
  REQUIRE(sets.size() == 1);
  CHECK(sets[0].first == "track.gauge_max_in");
  CHECK(sets[0].second == "57.25");
  const EnvelopeVariable a = envelope_variable("alignment", base);
  std::vector<std::string> text;
  for (const auto& [k, v] : envelope_sets(a, 0.75, base, true)) text.push_back(k + "=" + v);
  const Scenario s = load_scenario("", text);
  REQUIRE(s.track.segments.size() == 2);
  CHECK(s.track.segments[0].length == Approx(78.0 * 12));  // 2 rail lengths of lead-in, in
  CHECK(s.track.segments[1].cusp_left == Approx(0.75));    // the left (outer) rail outward (+y) ...
  CHECK(s.track.segments[1].cusp_right == Approx(-0.75));  // ... and the right rail with it (+y)
  CHECK(s.track.joints == simcar::JointLayout::symmetric);
  const EnvelopeVariable w = envelope_variable("sinusoid:50", base);
  CHECK(w.wavelength_ft == 50.0);
  CHECK(envelope_variable("sinusoid", base).wavelength_ft == 39.0);
}

namespace {

// A fake probe whose limit is known by construction: it trips ("fake") when the maximum gauge
// exceeds 57.0 + 0.02 x speed - 0.01 x curve (in), so the least over speeds is the slowest's.
std::atomic<int> fake_calls{0};
std::vector<std::string> fake_gauge(const Scenario& s, const std::vector<std::string>&) {
  ++fake_calls;
  const double limit = 57.0 + 0.02 * s.speed_mph - 0.01 * s.track.curve_deg;
  return s.track.gauge_max_in > limit ? std::vector<std::string>{"fake"} : std::vector<std::string>{};
}

EnvelopeSpec gauge_spec(std::vector<double> speeds) {
  EnvelopeSpec s;
  s.speeds_mph = std::move(speeds);
  s.curves_deg = {0, 5};
  s.variables = {"gauge"};
  s.criteria = {"wheel_l_over_v"};
  s.tol = 0.01;
  return s;
}

}  // namespace

TEST_CASE("class allowances on tangent track: the 213.53(b) gauge table, and alignment where it governs",
          "[envelope]") {
  const Scenario tangent = load_scenario("", {"track.curve_deg=0"});
  const EnvelopeVariable g = envelope_variable("gauge", tangent);
  // classes 1-4: the maximum gauge of §213.53(b), within the bisection's 0.001 in
  CHECK(class_allowance(g, tangent, 1).allowance.value() == Approx(58.0).margin(0.001));
  CHECK(class_allowance(g, tangent, 2).allowance.value() == Approx(57.75).margin(0.001));
  CHECK(class_allowance(g, tangent, 3).allowance.value() == Approx(57.75).margin(0.001));
  CHECK(class_allowance(g, tangent, 4).allowance.value() == Approx(57.5).margin(0.001));
  CHECK(class_allowance(g, tangent, 1).governing_rule.find("213.53") != std::string::npos);
  // class 5: the high rail's cusp is also an alignment deviation, and §213.55's 3/4 in mid-offset
  // of a 62-ft line stops it before the gauge table's 57.5 in: the cusp is at least 3/4 in
  const ClassVerdict c5 = class_allowance(g, tangent, 5);
  CHECK(c5.allowance.value() < 57.5);
  CHECK(c5.allowance.value() > 56.5 + track::limits(5).alignment_tangent_62ft_in - 0.001);
  CHECK(c5.governing_rule.find("213.55") != std::string::npos);
}

TEST_CASE("envelope on a fake probe: the least over the speeds, verdicts over the speeds a class allows",
          "[envelope]") {
  EnvelopeOptions o;
  o.probe = fake_gauge;
  o.jobs = 2;
  const EnvelopeResult r = run_envelope(gauge_spec({10, 30}), o);
  REQUIRE(r.cells.size() == 2);
  CHECK(r.failed == 0);
  for (const EnvelopeCell& c : r.cells) {
    const double at10 = 57.2 - 0.01 * c.curve_deg, at30 = 57.6 - 0.01 * c.curve_deg;
    REQUIRE(c.searches.size() == 2);
    for (const auto& s : c.searches) {
      const double known = 57.0 + 0.02 * s.speed_mph - 0.01 * c.curve_deg;
      CHECK(s.status == "bracketed");
      CHECK(s.safe <= known);
      CHECK(*s.trips > known);
      CHECK(*s.trips - s.safe <= 0.01);
    }
    // the cell: the slower speed governs
    CHECK(*c.safe <= at10);
    CHECK(*c.trips > at10);
    CHECK(*c.trips - *c.safe <= 0.01);
    CHECK(*c.governing_speed == 10);
    CHECK(c.tripped_by == std::vector<std::string>{"fake"});
    CHECK(*c.limit == Approx(at10).margin(0.01));
    // classes 1 and 2 allow 10 mph only (213.9: 10, 25 mph); classes 3-5 both speeds: all see 10 mph
    for (const ClassVerdict& v : c.classes) {
      REQUIRE(v.allowance);
      CHECK(*v.margin == Approx(*c.limit - *v.allowance));
      CHECK(v.verdict == (*v.allowance <= *c.safe    ? "keeps"
                          : *v.allowance >= *c.trips ? "does_not_keep"
                                                     : "undecided"));
    }
    if (c.curve_deg == 0)  // tangent: classes 1-4 allow 58.0, 57.75, 57.75, 57.5 in, all beyond 57.2
      for (int k = 0; k < 4; ++k) CHECK(c.classes[static_cast<std::size_t>(k)].verdict == "does_not_keep");
    CHECK(at30 > at10);
  }
}

TEST_CASE("envelope: a class sees only the speeds it allows", "[envelope]") {
  // trips above 57.0 + 0.02 v: at 10 mph 57.2, at 40 mph 57.8. Tangent, class 1 allows 58.0 at
  // up to 10 mph, class 3 57.75 at up to 40 mph
  std::vector<std::string> (*probe)(
      const Scenario&, const std::vector<std::string>&) = [](const Scenario& s, const std::vector<std::string>&) {
    return s.track.gauge_max_in > 57.0 + 0.02 * s.speed_mph ? std::vector<std::string>{"fake"}
                                                            : std::vector<std::string>{};
  };
  EnvelopeOptions o;
  o.probe = probe;
  EnvelopeSpec spec = gauge_spec({40});
  spec.curves_deg = {0};
  const EnvelopeResult r = run_envelope(spec, o);
  REQUIRE(r.cells.size() == 1);
  const EnvelopeCell& c = r.cells[0];
  CHECK(c.classes[0].verdict == "no_speed");  // class 1: 10 mph, the range is 40 mph
  CHECK(c.classes[1].verdict == "no_speed");  // class 2: 25 mph
  CHECK(c.classes[2].verdict == "keeps");     // class 3: 57.75 <= 57.8
  CHECK(*c.classes[2].margin == Approx(0.05).margin(0.01));
  CHECK(c.classes[3].verdict == "keeps");  // class 4: 57.5
  spec.speeds_mph = {10, 40};
  const EnvelopeResult r2 = run_envelope(spec, o);
  const EnvelopeCell& c2 = r2.cells[0];
  CHECK(c2.classes[0].verdict == "does_not_keep");  // class 1 at 10 mph: 57.2 < 58.0
  CHECK(*c2.classes[0].margin == Approx(57.2 - 58.0).margin(0.01));
  CHECK(c2.classes[2].verdict == "does_not_keep");  // class 3 sees 10 mph too
}

TEST_CASE("envelope: trips at the range's start, safe over the range", "[envelope]") {
  EnvelopeOptions o;
  o.probe = [](const Scenario&, const std::vector<std::string>&) { return std::vector<std::string>{"always"}; };
  EnvelopeSpec spec = gauge_spec({15});
  const EnvelopeResult a = run_envelope(spec, o);
  for (const auto& c : a.cells) {
    CHECK(c.searches[0].status == "trips_at_start");
    CHECK(c.searches[0].probes.size() == 1);
    CHECK_FALSE(c.safe);
    CHECK(*c.trips == 56.5);
    CHECK(c.classes[1].verdict == "does_not_keep");
  }
  o.probe = [](const Scenario&, const std::vector<std::string>&) { return std::vector<std::string>{}; };
  const EnvelopeResult b = run_envelope(spec, o);
  for (const auto& c : b.cells) {
    CHECK(c.searches[0].status == "safe_over_range");
    CHECK(*c.safe == 59.5);
    CHECK_FALSE(c.trips);
    CHECK(c.classes[0].verdict == "no_speed");  // class 1 allows 10 mph, the range is 15 mph
    CHECK(c.classes[1].verdict == "keeps");
    CHECK(c.classes[1].margin_at_least);
  }
  // a run that fails numerically above 58 in counts as a trip, named run_failed, with its message
  o.probe = [](const Scenario& s, const std::vector<std::string>&) -> std::vector<std::string> {
    if (s.track.gauge_max_in > 58.0) throw NumericalError("left the model's range");
    return {};
  };
  const EnvelopeResult d = run_envelope(spec, o);
  CHECK(d.failed == 0);
  CHECK(*d.cells[0].safe <= 58.0);
  CHECK(*d.cells[0].trips > 58.0);
  CHECK(d.cells[0].tripped_by == std::vector<std::string>{"run_failed"});
  CHECK(d.cells[0].searches[0].probes[1].note == "left the model's range");  // the probe at 59.5
  // a probe that throws anything else: the search fails, the others go on, the cell says why
  o.probe = [](const Scenario& s, const std::vector<std::string>&) -> std::vector<std::string> {
    if (s.track.curve_deg > 0) throw std::runtime_error("broke");
    return {};
  };
  const EnvelopeResult f = run_envelope(spec, o);
  CHECK(f.failed == 1);
  CHECK(f.cells[0].error.empty());
  CHECK(f.cells[1].error.find("broke") != std::string::npos);
  CHECK(f.cells[1].classes[2].verdict == "not_applicable");
}

TEST_CASE("envelope --resume: finished searches are read back when their inputs match", "[envelope]") {
  const fs::path dir = fs::temp_directory_path() / "simcar-test-envelope-resume";
  fs::remove_all(dir);
  EnvelopeOptions o;
  o.probe = fake_gauge;
  o.out_dir = dir.string();
  fake_calls = 0;
  const EnvelopeResult first = run_envelope(gauge_spec({10, 20}), o);
  const int calls = fake_calls;
  CHECK(calls == first.runs);
  CHECK(calls > 8);
  o.resume = true;
  fake_calls = 0;
  const EnvelopeResult again = run_envelope(gauge_spec({10, 20}), o);
  CHECK(fake_calls == 0);
  CHECK(again.resumed == 4);
  CHECK(envelope_csv_text(again) == envelope_csv_text(first));
  // another criterion: the inputs differ, so every search runs again
  EnvelopeSpec other = gauge_spec({10, 20});
  other.criteria = {"min_wheel_load"};
  fake_calls = 0;
  (void)run_envelope(other, o);
  CHECK(fake_calls == calls);
  // the files, whole: json, csv and an extra one together
  write_envelope(first, dir.string(), {{"envelope.html", "<html></html>\n"}});
  for (const char* f : {"envelope.json", "envelope.csv", "envelope.html"}) CHECK(fs::exists(dir / f));
  CHECK_FALSE(fs::exists(dir / "envelope.json.tmp"));
  std::ifstream in(dir / "envelope.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j.at("cells").size() == 2);
  CHECK(j.at("cells")[0].at("classes").size() == 5);
  fs::remove_all(dir);
}

TEST_CASE("class allowances of staggered low joints: the harmonics footnote and the warp limit", "[envelope]") {
  // low joints of depth h on both rails, staggered by half a rail: the crosslevel swings from
  // -h at a left joint to +h at the right joint 19.5 ft on, a difference of 2h between every
  // pair of joints. Classes 2-5: §213.63(a) footnote 2, 1 1/4 in -> h = 5/8 in. Class 1 (no
  // harmonics limit): the warp limit of 3 in within 62 ft -> h = 1 1/2 in.
  const Scenario tangent = load_scenario("", {"track.curve_deg=0"});
  const EnvelopeVariable x = envelope_variable("crosslevel", tangent);
  const ClassVerdict c1 = class_allowance(x, tangent, 1);
  CHECK(c1.allowance.value() == Approx(1.5).margin(0.001));
  CHECK(c1.governing_rule.find("warp") != std::string::npos);
  for (int c = 2; c <= 5; ++c) {
    const ClassVerdict v = class_allowance(x, tangent, c);
    CHECK(v.allowance.value() == Approx(0.625).margin(0.001));
    CHECK(v.governing_rule.find("harmonics") != std::string::npos);
  }
}

TEST_CASE("class 5 allowance of a sinusoid: the endless sine's mid-offset, or the start's", "[envelope]") {
  // §213.55(a) class 5 tangent: 3/4 in mid-offset of a 62-ft line. A sine of double amplitude A
  // and wavelength L: an endless one has the offset (A/2)(1 - cos(2 pi 31/L)); at the start of
  // the sinusoid, with the line's rear end on the straight lead-in, it is (A/2) max over
  // theta < 2 pi 31/L of |sin(theta) - sin(theta + 2 pi 31/L)/2|.
  const double pi = std::acos(-1.0);
  const Scenario tangent = load_scenario("", {"track.curve_deg=0"});
  const double k75 = 2 * pi * 31 / 75, k39 = 2 * pi * 31 / 39;
  const double endless75 = 2 * 0.75 / (1 - std::cos(k75));  // 0.8085 in
  double start39 = 0;
  for (int i = 0; i <= 100000; ++i) {
    const double th = k39 * i / 100000;
    start39 = std::max(start39, std::fabs(std::sin(th) - 0.5 * std::sin(th + k39)));
  }
  CHECK(endless75 == Approx(0.8085).margin(1e-4));
  CHECK(2 * 0.75 / start39 == Approx(1.5216).margin(1e-4));
  CHECK(class_allowance(envelope_variable("sinusoid:75", tangent), tangent, 5).allowance.value() ==
        Approx(endless75).margin(0.002));
  CHECK(class_allowance(envelope_variable("sinusoid:39", tangent), tangent, 5).allowance.value() ==
        Approx(2 * 0.75 / start39).margin(0.002));
}
