// The safe envelope of a car against the FRA track classes: see simcar/run/envelope.hpp and
// docs/envelope.md.
#include "simcar/run/envelope.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "simcar/core/bisect.hpp"
#include "simcar/core/error.hpp"
#include "simcar/io/files.hpp"
#include "simcar/output/criteria.hpp"
#include "simcar/output/measures.hpp"
#include "simcar/run/batch.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/study.hpp"
#include "simcar/track/part213.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::string joined(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string o;
  for (const auto& s : v) o += (o.empty() ? "" : sep) + s;
  return o;
}

// the scenario of a spec at one curvature and speed, with extra overrides
Scenario spec_scenario(const EnvelopeSpec& spec, double curve_deg, double speed_mph,
                       const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> sets;
  for (const auto& [k, v] : spec.set) sets.push_back(k + "=" + v);
  sets.push_back("track.curve_deg=" + num(curve_deg));
  sets.push_back("speed_mph=" + num(speed_mph));
  for (const auto& [k, v] : extra) sets.push_back(k + "=" + v);
  return load_scenario(spec.scenario_path, sets);
}

// a scenario with overrides applied to an already loaded one
Scenario with_sets(const Scenario& base, const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> sets;
  for (const auto& [k, v] : extra) sets.push_back(k + "=" + v);
  return parse_scenario(to_json_string(base), "the envelope's scenario", sets);
}

// a search's file name: letters, digits, '-', '_' and '.'
std::string file_id(const std::string& variable, double curve, double speed) {
  std::string id = variable + "_" + num(curve) + "deg_" + num(speed) + "mph";
  for (char& c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '-';
  return id;
}

}  // namespace

// --- variables --------------------------------------------------------------------------------

EnvelopeVariable envelope_variable(const std::string& name, const Scenario& base) {
  if (!base.track.geometry_file.empty() || !base.track.segments.empty())
    throw InputError("--vars",
                     "the envelope varies the analytic track (lead-in + perturbed rail lengths); the "
                     "scenario gives " +
                         std::string(base.track.geometry_file.empty() ? "track.segments" : "a geometry file"));
  EnvelopeVariable v;
  v.name = name;
  if (name == "gauge") {
    // §5.2.2, §6.1.3: outward cusps of the high rail at its joints, the minimum gauge fixed
    v.field = "track.gauge_max_in";
    v.description =
        "maximum gauge at the high rail's cusped joints, in (minimum gauge " + num(base.track.gauge_min_in) + " in)";
    v.from = base.track.gauge_min_in;
    // the report's search range (§6.1.3: to 59.5 in), at least 0.5 in, within the field's 60 in
    v.to = std::min(60.0, std::max(59.5, v.from + 0.5));
    v.tol = 0.05;
    v.allowance_to = 60.0;  // the scenario's upper bound of track.gauge_max_in
  } else if (name == "crosslevel") {
    // §5.2.3, §6.1.4: staggered low joints of this depth on both rails
    v.field = "track.crosslevel_cusp_in";
    v.description = "depth of the low joints on both rails (crosslevel cusps), in";
    v.from = 0.0;
    v.to = 1.5;  // twice the deepest of §5.5 (0.75 in), which already rolls the car over 5 deg
    v.tol = 0.02;
    v.allowance_to = 3.0;  // the scenario's upper bound
  } else if (name == "alignment") {
    // both rails displaced together toward the outside of the curve at opposite joints: a
    // lateral kink of the whole track at constant gauge (track.segments, symmetric joints)
    v.field = "track.segments";
    v.description =
        "alignment cusp of both rails together at opposite (symmetric) joints, toward the curve's outside, in";
    v.from = 0.0;
    v.to = 2.0;  // beyond the gauge cusps the report's curves fail at (§6.1.3: 1.25-1.5 in)
    v.tol = 0.05;
    v.allowance_to = 6.0;  // the scenario's bound of a segment's cusp
  } else if (name == "sinusoid" || name.rfind("sinusoid:", 0) == 0) {
    // §5.6, §6.1.5: sinusoidal alignment of both rails at constant gauge
    v.field = "track.sine_double_amplitude_in";
    v.wavelength_ft = base.track.sine_wavelength_ft;
    if (name.size() >= 9) {  // "sinusoid:" with no W is refused as a bad W
      const std::string w = name.substr(9);
      double x = 0;
      const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
      if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !(x >= 1.0 && x <= 1000.0))
        throw InputError("--vars", "'" + name.substr(0, 40) + "': the wavelength of sinusoid:W is W ft, 1 to 1000");
      v.wavelength_ft = x;
    }
    v.description = "peak-to-peak sinusoidal alignment, wavelength " + num(v.wavelength_ft) + " ft, in";
    v.from = 0.0;
    v.to = 6.0;  // the report's range (0.25-6 in, §5.6)
    v.tol = 0.05;
    v.allowance_to = 12.0;  // the scenario's upper bound
  } else {
    throw InputError("--vars", "unknown variable '" + name.substr(0, 40) +
                                   "' (allowed: gauge, crosslevel, alignment, sinusoid, sinusoid:W with W the "
                                   "wavelength in ft)");
  }
  return v;
}

std::vector<std::pair<std::string, std::string>> envelope_sets(const EnvelopeVariable& v, double value,
                                                               const Scenario& base, bool isolated) {
  const TrackScenario& t = base.track;
  std::vector<std::pair<std::string, std::string>> out;
  const auto keep = [&](const char* name) { return !isolated && v.name.rfind(name, 0) != 0; };
  if (v.name == "gauge") {
    out.emplace_back("track.gauge_max_in", num(value));
  } else if (v.name == "crosslevel") {
    out.emplace_back("track.crosslevel_cusp_in", num(value));
  } else if (v.name.rfind("sinusoid", 0) == 0) {
    out.emplace_back("track.sine_wavelength_ft", num(v.wavelength_ft));
    out.emplace_back("track.sine_double_amplitude_in", num(value));
  } else if (v.name == "alignment") {
    // the layout the scenario would make (lead-in, then perturbed rail lengths), as segments
    // with both rails' cusps in the same direction: + y (left) for a right-hand curve, whose
    // left rail is outer, and for tangent track; - y for a left-hand curve
    const double L = t.rail_length_ft;
    const bool left_curve = t.curve_direction == track::CurveDirection::left;
    const double gauge_cusp = keep("gauge") ? t.gauge_max_in - t.gauge_min_in : 0.0;
    const double low = keep("crosslevel") ? t.crosslevel_cusp_in : 0.0;
    const double sine = keep("sinusoid") ? t.sine_double_amplitude_in : 0.0;
    json seg = json::array();
    if (t.lead_in_rail_lengths > 0) seg.push_back({{"length_ft", L * t.lead_in_rail_lengths}});
    json p = {{"length_ft", L * t.perturbed_rail_lengths},
              {"cusp_left_in", left_curve ? -value : value + gauge_cusp},
              {"cusp_right_in", left_curve ? value + gauge_cusp : -value},
              {"low_joint_left_in", low},
              {"low_joint_right_in", low},
              {"sine_double_amplitude_in", sine}};
    seg.push_back(p);
    out.emplace_back("track.joints", "\"symmetric\"");
    out.emplace_back("track.segments", seg.dump());
    return out;
  }
  if (isolated) {
    if (v.name != "gauge") out.emplace_back("track.gauge_max_in", num(t.gauge_min_in));
    if (v.name != "crosslevel") out.emplace_back("track.crosslevel_cusp_in", "0");
    if (v.name.rfind("sinusoid", 0) != 0) out.emplace_back("track.sine_double_amplitude_in", "0");
  }
  return out;
}

// --- criteria ---------------------------------------------------------------------------------

std::vector<std::string> envelope_criterion_names() {
  std::vector<std::string> out;
  for (const auto& c : output::criteria_table()) out.emplace_back(c.name);
  for (const auto& m : output::measure_table()) out.emplace_back(m.name);
  return out;
}

std::vector<std::string> default_envelope_criteria() {
  // today's climb criteria in their windowed forms, the wheel unloading criterion, and the
  // report's wheel drop with rail deflection (the mode §6.1.3 finds governing on cusped curves)
  return {"wheel_l_over_v_windowed", "min_wheel_load", "wheel_drop_with_rail_deflection"};
}

std::vector<std::string> run_envelope_probe(const Scenario& s, const std::vector<std::string>& criteria) {
  const RunResult r = run_scenario(s, {});
  std::vector<std::string> out;
  for (const auto& name : criteria) {
    bool tripped = false;
    for (int k = 0; k < output::kCriteria; ++k)
      if (name == output::criteria_table()[static_cast<std::size_t>(k)].name)
        tripped = r.criteria[static_cast<std::size_t>(k)].tripped;
    for (const auto& m : r.measures)
      if (name == m.name) tripped = m.crossed;
    if (tripped) out.push_back(name);
  }
  if (r.stats.derailment.occurred) out.emplace_back("derailed");
  return out;
}

double class_max_freight_speed_mph(int fra_class) {
  // 49 CFR 213.9(a): the maximum allowable operating speed of freight trains by class
  static const double speeds[] = {10, 25, 40, 60, 80};
  if (fra_class < 1 || fra_class > 5) throw InputError("fra_class", "must be 1-5");
  return speeds[fra_class - 1];
}

// --- parsing and checks -----------------------------------------------------------------------

namespace {
bool parse_double(const std::string& s, double& x) {
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, s.data() + s.size(), x);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(x);
}
}  // namespace

std::vector<double> parse_speed_range(const std::string& text, const std::string& option) {
  const std::string what =
      "'" + text.substr(0, 40) + "' is not A:B:STEP, A:B or one speed, mph, with 1 <= A <= B <= 80 and STEP > 0";
  std::vector<double> x;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ':');) {
    double v = 0;
    if (!parse_double(item, v)) throw InputError(option, what);
    x.push_back(v);
  }
  if (x.empty() || x.size() > 3 || (!text.empty() && text.back() == ':')) throw InputError(option, what);
  const double a = x[0], b = x.size() > 1 ? x[1] : x[0], step = x.size() > 2 ? x[2] : 1.0;
  if (!(a >= 1.0 && b <= 80.0 && a <= b && step > 0.0)) throw InputError(option, what);
  if ((b - a) / step > 200) throw InputError(option, "'" + text.substr(0, 40) + "' gives more than 200 speeds");
  std::vector<double> out;
  for (int k = 0;; ++k) {
    const double v = a + k * step;
    if (v > b + 1e-9 * std::max(1.0, b)) break;
    out.push_back(std::round(v * 1e9) / 1e9);
  }
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option, double lo, double hi,
                                      const std::string& unit) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    double v = 0;
    if (!parse_double(item, v) || v < lo || v > hi)
      throw InputError(option, "'" + item.substr(0, 40) + "' is not a number from " + num(lo) + " to " + num(hi) +
                                   (unit.empty() ? "" : " " + unit) + " (a comma-separated list)");
    out.push_back(v);
  }
  if (out.empty() || text.back() == ',')
    throw InputError(option, "'" + text.substr(0, 40) + "' is not a comma-separated list of numbers from " + num(lo) +
                                 " to " + num(hi) + (unit.empty() ? "" : " " + unit));
  return out;
}

std::vector<std::string> parse_name_list(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) throw InputError(option, "'" + text.substr(0, 60) + "' has an empty name");
    out.push_back(item);
  }
  if (out.empty() || text.back() == ',') throw InputError(option, "'" + text.substr(0, 60) + "' has an empty name");
  return out;
}

void validate_envelope_spec(const EnvelopeSpec& spec) {
  if (spec.speeds_mph.empty()) throw InputError("--speeds", "no speeds");
  for (double v : spec.speeds_mph)
    if (!(v >= 1.0 && v <= 80.0)) throw InputError("--speeds", "speed " + num(v) + " mph is outside 1-80 mph");
  if (spec.curves_deg.empty()) throw InputError("--curves", "no curvatures");
  for (double c : spec.curves_deg)
    if (!(c >= 0.0 && c <= 30.0)) throw InputError("--curves", "curvature " + num(c) + " deg is outside 0-30 deg");
  // each (variable, curvature, speed) names one search file: no value twice
  for (std::size_t i = 0; i < spec.speeds_mph.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (spec.speeds_mph[i] == spec.speeds_mph[k])
        throw InputError("--speeds", "speed " + num(spec.speeds_mph[i]) + " mph is named twice");
  for (std::size_t i = 0; i < spec.curves_deg.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (spec.curves_deg[i] == spec.curves_deg[k])
        throw InputError("--curves", "curvature " + num(spec.curves_deg[i]) + " deg is named twice");
  if (spec.variables.empty()) throw InputError("--vars", "no variables");
  if (spec.criteria.empty()) throw InputError("--criteria", "no criteria");
  if (!(spec.tol >= 0.0 && spec.tol <= 1.0))
    throw InputError("--tol", "value " + num(spec.tol) + " in must be > 0 and at most 1 in");
  const auto names = envelope_criterion_names();
  std::set<std::string> seen;
  for (const auto& c : spec.criteria) {
    if (std::find(names.begin(), names.end(), c) == names.end())
      throw InputError("--criteria", "unknown criterion '" + c.substr(0, 40) + "' (allowed: " + joined(names) + ")");
    if (!seen.insert(c).second) throw InputError("--criteria", "'" + c + "' is named twice");
  }
  const std::size_t searches = spec.speeds_mph.size() * spec.curves_deg.size() * spec.variables.size();
  if (searches > 20000)
    throw InputError("--speeds/--curves/--vars", std::to_string(searches) + " searches: at most 20,000");
  // the scenario and every --set load, at every curvature (the loader names the field)
  const Scenario base = spec_scenario(spec, spec.curves_deg.front(), spec.speeds_mph.front(), {});
  seen.clear();
  std::set<std::string> ids;
  for (const auto& name : spec.variables) {
    const EnvelopeVariable v = envelope_variable(name, base);
    // one variable under two names (sinusoid, sinusoid:39 and sinusoid:39.0 on a 39 ft scenario)
    // is one search made twice
    const std::string same = v.field + " " + num(v.wavelength_ft);
    if (!seen.insert(name).second || !ids.insert(file_id(name, 0, 0)).second || !seen.insert(same).second)
      throw InputError("--vars", "'" + name + "' is named twice (or is the same variable as another)");
    if (v.name == "gauge" && !(base.track.gauge_min_in < 60.0))
      throw InputError("--vars", "gauge: the scenario's minimum gauge leaves no range below 60 in");
    if (v.name == "alignment" && base.track.perturbed_rail_lengths < 1)
      throw InputError("--vars", "alignment needs track.perturbed_rail_lengths >= 1");
  }
  for (double c : spec.curves_deg) (void)spec_scenario(spec, c, spec.speeds_mph.front(), {});
}

// --- verdicts ---------------------------------------------------------------------------------

ClassVerdict class_verdict(std::optional<double> safe, std::optional<double> trips, std::optional<double> allowance,
                           bool allowance_lower_bound) {
  ClassVerdict c;
  c.allowance = allowance;
  if (!allowance) {
    c.verdict = "not_applicable";
    return c;
  }
  const double a = *allowance;
  const double eps = 1e-9 * std::max(1.0, std::fabs(a));
  std::optional<double> limit;
  if (safe && trips)
    limit = 0.5 * (*safe + *trips);
  else if (safe)
    limit = *safe, c.margin_at_least = true;  // nothing tripped up to the range's end
  else if (trips)
    limit = *trips;  // it tripped at the range's start
  if (limit) c.margin = *limit - a;
  if (safe && *safe >= a - eps)
    c.verdict = allowance_lower_bound ? "undecided" : "keeps";
  else if (trips && *trips <= a + eps)
    c.verdict = "does_not_keep";
  else
    c.verdict = safe || trips ? "undecided" : "not_applicable";
  return c;
}

ClassVerdict class_allowance(const EnvelopeVariable& v, const Scenario& base, int fra_class) {
  (void)track::limits(fra_class);  // InputError for a class outside 1-5
  const auto exceptions = [&](double x) {
    const Scenario s = with_sets(base, envelope_sets(v, x, base, true));
    const track::Geometry g(track_spec(s, s.vehicle));
    return track::check(g, fra_class).exceptions;
  };
  const auto rules = [](const std::vector<track::Exception>& ex) {
    std::vector<std::string> out;
    for (const auto& e : ex) {
      const std::string r = e.kind + " (" + e.rule + ")";
      if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
    }
    return joined(out, "; ");
  };
  ClassVerdict c;
  c.fra_class = fra_class;
  c.max_speed_mph = class_max_freight_speed_mph(fra_class);
  const auto at_from = exceptions(v.from);
  if (!at_from.empty()) {  // the bare track is outside the class already
    c.governing_rule = rules(at_from);
    return c;
  }
  const double top = std::max(v.allowance_to, v.to);
  const auto at_to = exceptions(top);
  if (at_to.empty()) {
    c.allowance = top;
    c.allowance_at_range_end = true;
    return c;
  }
  // bisection to 0.0001 in (far below the regulation's 1/8 in steps): lo passes, hi does not
  std::vector<track::Exception> at_hi = at_to;
  const auto passes = [&](double x) {  // keeps the exceptions of the last value that failed
    auto ex = exceptions(x);
    if (ex.empty()) return true;
    at_hi = std::move(ex);
    return false;
  };
  c.allowance = bisect(v.from, top, 1e-4, passes, 60).first;
  c.governing_rule = rules(at_hi);
  return c;
}

// --- the search -------------------------------------------------------------------------------

namespace {

struct Job {
  std::size_t cell;
  std::size_t speed;
};

EnvelopeSearch search_limit(const EnvelopeVariable& v, double tol, const Scenario& base,
                            const std::vector<std::string>& criteria, const EnvelopeProbeFn& probe_fn,
                            std::atomic<int>& runs) {
  EnvelopeSearch out;
  const auto probe = [&](double x) {
    const Scenario s = with_sets(base, envelope_sets(v, x, base));
    EnvelopeProbe p;
    p.value = x;
    try {
      p.tripped_by = probe_fn(s, criteria);
    } catch (const NumericalError& e) {
      // the car left the model's range (or a step failed): no criterion can be read, and the
      // value cannot be called safe, so it counts as a trip, named as such (docs/envelope.md)
      p.tripped_by = {"run_failed"};
      p.note = e.what();
    }
    ++runs;
    p.tripped = !p.tripped_by.empty();
    out.probes.push_back(p);
    return p.tripped;
  };
  const auto mark_trip = [&](double x) {
    out.trips = x;
    out.tripped_by = out.probes.back().tripped_by;
  };
  if (probe(v.from)) {
    out.status = "trips_at_start";
    mark_trip(v.from);
    return out;
  }
  if (!probe(v.to)) {
    out.status = "safe_over_range";
    out.safe = v.to;
    return out;
  }
  mark_trip(v.to);
  out.status = "bracketed";
  const auto safe = [&](double x) {  // a trip narrows the bracket from above
    if (!probe(x)) return true;
    mark_trip(x);
    return false;
  };
  out.safe = bisect(v.from, v.to, bisect_tolerance(tol, v.from, v.to), safe).first;
  return out;
}

json search_json(const EnvelopeSearch& s) {
  json probes = json::array();
  for (const auto& p : s.probes) {
    probes.push_back({{"value", p.value}, {"tripped", p.tripped}, {"tripped_by", p.tripped_by}});
    if (!p.note.empty()) probes.back()["note"] = p.note;
  }
  json j = {{"curve_deg", s.curve_deg},
            {"speed_mph", s.speed_mph},
            {"variable", s.variable},
            {"status", s.status},
            {"safe", s.status == "bracketed" || s.status == "safe_over_range" ? json(s.safe) : json(nullptr)},
            {"trips", opt(s.trips)},
            {"tripped_by", s.tripped_by},
            {"probes", probes}};
  if (!s.error.empty()) j["error"] = s.error;
  return j;
}

// the inputs that decide a search's result (compared on --resume)
json search_inputs(const EnvelopeVariable& v, double tol, const Scenario& base,
                   const std::vector<std::string>& criteria) {
  return {{"scenario", json::parse(to_json_string(base))},
          {"files_sha256", sha256_hex(scenario_file_bytes(base))},  // its geometry and profile files
          {"variable", v.name},
          {"from", v.from},
          {"to", v.to},
          {"tol", tol},
          {"criteria", criteria}};
}

std::optional<EnvelopeSearch> finished_search(const fs::path& file, const json& inputs) try {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("inputs") || j.at("inputs") != inputs || j.contains("error")) return std::nullopt;
  const json& r = j.at("result");
  EnvelopeSearch s;
  s.curve_deg = r.at("curve_deg");
  s.speed_mph = r.at("speed_mph");
  s.variable = r.at("variable");
  s.status = r.at("status");
  if (s.status != "bracketed" && s.status != "safe_over_range" && s.status != "trips_at_start") return std::nullopt;
  if (!r.at("safe").is_null()) s.safe = r.at("safe");
  if (!r.at("trips").is_null()) s.trips = r.at("trips").get<double>();
  s.tripped_by = r.at("tripped_by").get<std::vector<std::string>>();
  for (const json& p : r.at("probes"))
    s.probes.push_back(
        {p.at("value"), p.at("tripped"), p.at("tripped_by").get<std::vector<std::string>>(), p.value("note", "")});
  s.resumed = true;
  return s;
} catch (const json::exception&) {  // a damaged file: search again
  return std::nullopt;
}

// the least over some searches: the largest value safe at all of them, the least that tripped
struct Bracket {
  std::optional<double> safe, trips;
  std::optional<double> speed;
  std::vector<std::string> tripped_by;
  bool failed = false;
  bool any = false;
};
Bracket least(const std::vector<EnvelopeSearch>& searches, double max_speed) {
  Bracket b;
  bool safe_everywhere = true;
  double safe = INFINITY;
  for (const auto& s : searches) {
    if (s.speed_mph > max_speed + 1e-9) continue;
    b.any = true;
    if (s.status == "failed") {
      b.failed = true;
      continue;
    }
    if (s.status == "trips_at_start")
      safe_everywhere = false;
    else
      safe = std::min(safe, s.safe);
    if (s.trips && (!b.trips || *s.trips < *b.trips)) {
      b.trips = s.trips;
      b.speed = s.speed_mph;
      b.tripped_by = s.tripped_by;
    }
  }
  if (b.any && safe_everywhere && std::isfinite(safe)) b.safe = safe;
  return b;
}

}  // namespace

EnvelopeResult run_envelope(const EnvelopeSpec& spec, const EnvelopeOptions& options) {
  validate_envelope_spec(spec);
  const EnvelopeProbeFn probe_fn = options.probe ? options.probe : EnvelopeProbeFn(run_envelope_probe);
  EnvelopeResult result;
  result.spec = spec;
  result.scenario_json = to_json_string(spec_scenario(spec, spec.curves_deg.front(), spec.speeds_mph.front(), {}));
  // the cells and their searches' base scenarios (one per curvature and speed)
  std::vector<std::vector<Scenario>> bases;  // [curve][speed]
  for (double c : spec.curves_deg) {
    bases.emplace_back();
    for (double v : spec.speeds_mph) bases.back().push_back(spec_scenario(spec, c, v, {}));
  }
  std::vector<Job> jobs;
  for (const auto& name : spec.variables)
    for (std::size_t ci = 0; ci < spec.curves_deg.size(); ++ci) {
      EnvelopeCell cell;
      cell.curve_deg = spec.curves_deg[ci];
      cell.variable = envelope_variable(name, bases[ci].front());
      if (spec.tol > 0.0) cell.variable.tol = spec.tol;
      cell.searches.resize(spec.speeds_mph.size());
      for (std::size_t si = 0; si < spec.speeds_mph.size(); ++si) jobs.push_back({result.cells.size(), si});
      result.cells.push_back(cell);
    }
  const fs::path dir = options.out_dir.empty() ? fs::path() : fs::path(options.out_dir) / "searches";
  if (!dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw OutputError(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  }
  std::atomic<int> runs{0};
  std::mutex report;
  int done = 0;
  const auto curve_index = [&](double c) {
    return static_cast<std::size_t>(std::find(spec.curves_deg.begin(), spec.curves_deg.end(), c) -
                                    spec.curves_deg.begin());
  };
  parallel_for(static_cast<int>(jobs.size()), options.jobs, [&](int k) {
    const Job& job = jobs[static_cast<std::size_t>(k)];
    EnvelopeCell& cell = result.cells[job.cell];
    const Scenario& base = bases[curve_index(cell.curve_deg)][job.speed];
    EnvelopeSearch& s = cell.searches[job.speed];
    const json inputs = search_inputs(cell.variable, cell.variable.tol, base, spec.criteria);
    const fs::path file =
        dir.empty() ? fs::path()
                    : dir / (file_id(cell.variable.name, cell.curve_deg, spec.speeds_mph[job.speed]) + ".json");
    try {
      std::optional<EnvelopeSearch> old;
      if (options.resume && !dir.empty()) old = finished_search(file, inputs);
      if (old) {
        s = *old;
      } else {
        s = search_limit(cell.variable, cell.variable.tol, base, spec.criteria, probe_fn, runs);
      }
    } catch (const std::exception& e) {
      s = EnvelopeSearch{};
      s.status = "failed";
      s.error = e.what();
    }
    s.curve_deg = cell.curve_deg;
    s.speed_mph = spec.speeds_mph[job.speed];
    s.variable = cell.variable.name;
    const std::lock_guard<std::mutex> lock(report);
    try {  // each search's file as it ends (whole or not at all), for --resume
      if (!dir.empty() && !s.resumed)
        io::write_file_whole(file.string(), json{{"inputs", inputs}, {"result", search_json(s)}}.dump(1) + "\n");
    } catch (const std::exception& e) {
      if (s.error.empty()) s.status = "failed", s.error = e.what();
    }
    ++done;
    if (options.progress) options.progress(done, static_cast<int>(jobs.size()));
  });
  result.runs = runs;
  // the cells: the least over the speeds, and each class's verdict over the speeds it allows
  for (EnvelopeCell& cell : result.cells) {
    for (const auto& s : cell.searches) {
      if (s.status == "failed") {
        ++result.failed;
        if (cell.error.empty()) cell.error = "at " + num(s.speed_mph) + " mph: " + s.error;
      }
      if (s.resumed) ++result.resumed;
    }
    const Bracket all = least(cell.searches, INFINITY);
    if (cell.error.empty()) {
      cell.safe = all.safe;
      cell.trips = all.trips;
      cell.governing_speed = all.speed;
      cell.tripped_by = all.tripped_by;
      if (all.safe && all.trips)
        cell.limit = 0.5 * (*all.safe + *all.trips);
      else if (all.safe)
        cell.limit = all.safe;
    }
    const Scenario& base = bases[curve_index(cell.curve_deg)].front();
    for (int c = 1; c <= 5; ++c) {
      ClassVerdict a = class_allowance(cell.variable, base, c);
      const Bracket b = least(cell.searches, a.max_speed_mph);
      ClassVerdict v = class_verdict(b.safe, b.trips, a.allowance, a.allowance_at_range_end);
      if (!b.any)
        v.verdict = "no_speed", v.margin.reset();
      else if (b.failed)
        v.verdict = "not_applicable", v.margin.reset();
      v.fra_class = c;
      v.max_speed_mph = a.max_speed_mph;
      v.allowance_at_range_end = a.allowance_at_range_end;
      v.governing_rule = a.governing_rule;
      cell.classes[static_cast<std::size_t>(c - 1)] = v;
    }
  }
  return result;
}

// --- output -----------------------------------------------------------------------------------

std::string envelope_json_text(const EnvelopeResult& r) {
  json cells = json::array();
  for (const auto& c : r.cells) {
    json classes = json::array();
    for (const auto& v : c.classes)
      classes.push_back({{"class", v.fra_class},
                         {"max_freight_speed_mph", v.max_speed_mph},
                         {"allowance", opt(v.allowance)},
                         {"allowance_at_range_end", v.allowance_at_range_end},
                         {"governing_rule", v.governing_rule},
                         {"verdict", v.verdict},
                         {"margin", opt(v.margin)},
                         {"margin_at_least", v.margin_at_least}});
    json searches = json::array();
    for (const auto& s : c.searches) searches.push_back(search_json(s));
    json cell = {{"variable", c.variable.name},
                 {"field", c.variable.field},
                 {"description", c.variable.description},
                 {"curve_deg", c.curve_deg},
                 {"from", c.variable.from},
                 {"to", c.variable.to},
                 {"tol", c.variable.tol},
                 {"safe", opt(c.safe)},
                 {"trips", opt(c.trips)},
                 {"limit", opt(c.limit)},
                 {"limit_at_range_end", c.safe && !c.trips},
                 {"governing_speed_mph", opt(c.governing_speed)},
                 {"tripped_by", c.tripped_by},
                 {"classes", classes},
                 {"searches", searches}};
    if (!c.error.empty()) cell["error"] = c.error;
    cells.push_back(cell);
  }
  json set = json::object();
  for (const auto& [k, v] : r.spec.set) set[k] = json::parse(v);
  return json{{"scenario_path", r.spec.scenario_path},
              {"set", set},
              {"scenario", json::parse(r.scenario_json)},
              {"speeds_mph", r.spec.speeds_mph},
              {"curves_deg", r.spec.curves_deg},
              {"variables", r.spec.variables},
              {"criteria", r.spec.criteria},
              {"runs", r.runs},
              {"resumed_searches", r.resumed},
              {"failed_searches", r.failed},
              {"cells", cells}}
             .dump(2) +
         "\n";
}

std::string envelope_csv_text(const EnvelopeResult& r) {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  const auto f = [](const std::optional<double>& v) { return v ? num(std::round(*v * 1e6) / 1e6) : std::string(); };
  o << "variable,curve_deg,safe_in,trips_in,limit_in,limit_at_range_end,governing_speed_mph,tripped_by";
  for (int c = 1; c <= 5; ++c)
    o << ",class" << c << "_allowance_in,class" << c << "_verdict,class" << c << "_margin_in";
  o << ",error\n";
  for (const auto& c : r.cells) {
    o << c.variable.name << ',' << num(c.curve_deg) << ',' << f(c.safe) << ',' << f(c.trips) << ',' << f(c.limit) << ','
      << (c.safe && !c.trips ? "true" : "false") << ',' << f(c.governing_speed) << ',' << joined(c.tripped_by, " ");
    for (const auto& v : c.classes)
      o << ',' << f(v.allowance) << ',' << v.verdict << ',' << (v.margin_at_least && v.margin ? ">=" : "")
        << f(v.margin);
    std::string e = c.error;
    for (char& ch : e)
      if (ch == ',' || ch == '\n' || ch == '"') ch = ' ';
    o << ',' << e << '\n';
  }
  return o.str();
}

std::string envelope_table_text(const EnvelopeResult& r) {
  std::ostringstream o;
  const auto f = [](const std::optional<double>& v, int digits) {  // to_chars: a '.' in any locale
    if (!v) return std::string("-");
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, *v, std::chars_format::fixed, digits).ptr;
    return std::string(buf, end);
  };
  char line[256];
  std::snprintf(line, sizeof line, "  %-12s %5s %9s %6s  %-34s %s\n", "variable", "curve", "limit, in", "at mph",
                "tripped by", "class 1-5: allowance verdict margin");
  o << line;
  for (const auto& c : r.cells) {
    const std::string limit = (c.safe && !c.trips ? ">=" : "") + f(c.limit, 3);
    std::snprintf(line, sizeof line, "  %-12s %5s %9s %6s  %-34s", c.variable.name.c_str(), num(c.curve_deg).c_str(),
                  limit.c_str(),
                  f(c.governing_speed, 1).c_str(), (c.error.empty() ? joined(c.tripped_by, ",") : "FAILED").c_str());
    o << line;
    for (const auto& v : c.classes) {
      const std::string verdict = v.verdict == "keeps"           ? "keeps"
                                  : v.verdict == "does_not_keep" ? "NOT"
                                  : v.verdict == "undecided"     ? "undec"
                                  : v.verdict == "no_speed"      ? "nospd"
                                                                 : "n/a";
      o << " | " << f(v.allowance, 3) << ' ' << verdict << ' ' << (v.margin && *v.margin >= 0 ? "+" : "")
        << f(v.margin, 3);
    }
    o << '\n';
  }
  return o.str();
}

void write_envelope(const EnvelopeResult& r, const std::string& out_dir,
                    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw OutputError(out_dir + ": cannot create the output folder (" + ec.message() + ")");
  std::vector<std::pair<std::string, std::string>> files = {{"envelope.json", envelope_json_text(r)},
                                                            {"envelope.csv", envelope_csv_text(r)}};
  files.insert(files.end(), extra.begin(), extra.end());
  std::vector<std::unique_ptr<io::AtomicFile>> out;
  for (const auto& [name, content] : files) {
    out.push_back(std::make_unique<io::AtomicFile>((fs::path(out_dir) / name).string()));
    out.back()->stream() << content;
    out.back()->check();
  }
  for (auto& f : out) f->close();  // every file written and synced before any is renamed
  std::vector<std::string> targets;
  for (const auto& f : out) targets.push_back(f->path());
  io::check_replaceable(targets);
  for (auto& f : out) f->commit();
}

}  // namespace simcar
