// summary.json, written and read in one place: see simcar/run/summary.hpp.
#include "simcar/run/summary.hpp"

#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/core/units.hpp"
#include "simcar/io/json.hpp"
#include "simcar/version.hpp"

namespace simcar {

using nlohmann::json;

namespace {

// a value that may not be finite (a criterion never evaluated): null in the file
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_or_nan(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

json where_json(const output::Where& w) {
  json e = {{"at_ft", w.at_ft}, {"at_s", w.at_s}, {"axle", w.axle}};
  if (w.side != 0) e["wheel"] = w.side > 0 ? "left" : "right";
  return e;
}
output::Where where_from(const json& e) {
  output::Where w;
  w.at_ft = e.at("at_ft");
  w.at_s = e.at("at_s");
  w.axle = e.at("axle");
  if (e.contains("wheel")) w.side = e.at("wheel") == "left" ? 1 : -1;
  return w;
}

}  // namespace

void stamp_summary(RunSummary& s) {
  s.simcar_version = version_string();
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  s.written_utc = std::string(buf, std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc));
}

std::string summary_json_text(const RunSummary& s) {
  json summary;
  // which simcar made it and when: the only fields (with wall_time_s) that differ between two
  // runs of one scenario by one build; comparisons of summaries mask them
  summary["simcar_version"] = s.simcar_version;
  summary["written_utc"] = s.written_utc;
  summary["scenario"] = json::parse(to_json_string(s.scenario));
  // auto resolved (integrator_of refuses only a scenario that could not have run)
  summary["integrator"] = name_of(integrator_of(s.scenario));
  summary["dt_s"] = s.scenario.dt_s;
  summary["simulated_time_s"] = s.stats.simulated_time;
  summary["wall_time_s"] = s.wall_time_s;
  summary["steps"] = s.stats.steps;
  summary["evaluations"] = s.stats.evaluations;
  summary["jacobians"] = s.stats.jacobians;
  summary["fallback_steps"] = s.stats.fallback_steps;
  summary["track_length_ft"] = s.track_length_ft;
  summary["superelevation_in"] = s.superelevation_in;
  summary["steady_state"] = {{"iterations", s.steady_iterations}, {"residual", s.steady_residual}};
  const integrate::Derailment& dr = s.stats.derailment;
  summary["derailed"] = dr.occurred ? json{{"at_ft", units::in_to_ft(dr.distance)},
                                           {"at_s", dr.time},
                                           {"axle", dr.axle},
                                           {"wheel", dr.left ? "left" : "right"},
                                           {"overlap_in", dr.overlap}}
                                    : json(nullptr);
  json jm = json::object();
  for (const auto& me : s.measures) {
    json e = {{"value", me.peak},
              {"unit", me.unit},
              {"at_ft", me.peak_at_ft},
              {"at_s", me.peak_at_s},
              {"threshold", me.threshold},
              {"crossed", me.crossed},
              {"direction", me.larger_is_worse ? "max" : "min"},
              {"marginal", me.marginal()}};
    if (me.peak_axle > 0) e["axle"] = me.peak_axle;
    e["first_crossed_at_ft"] = me.crossed ? json(me.first_crossed_at_ft) : json(nullptr);
    jm[me.name] = e;
  }
  summary["measures"] = jm;
  json jc = json::object();
  for (int k = 0; k < output::kCriteria; ++k) {
    const auto& info = output::criteria_table()[static_cast<std::size_t>(k)];
    const auto& r = s.criteria[static_cast<std::size_t>(k)];
    jc[info.name] = {{"value", finite_or_null(r.peak)},
                     {"unit", info.unit},
                     {"direction", info.direction},
                     {"threshold", r.threshold},
                     {"where", where_json(r.peak_at)},
                     {"longest_excursion_s", r.longest_s},
                     {"longest_excursion_ft", r.longest_ft},
                     {"tripped", r.tripped},
                     {"first_tripped", r.tripped ? where_json(r.tripped_at) : json(nullptr)}};
  }
  summary["criteria"] = jc;
  json jp = json::object();
  const auto& table = output::channel_table();
  for (int k = 0; k < output::kChannels; ++k) {
    const ChannelPeak& p = s.peaks[static_cast<std::size_t>(k)];
    jp[table[static_cast<std::size_t>(k)].name] = {{"max", p.max},
                                                   {"max_at_ft", p.max_at_ft},
                                                   {"min", p.min},
                                                   {"min_at_ft", p.min_at_ft},
                                                   {"unit", table[static_cast<std::size_t>(k)].unit}};
  }
  summary["peaks"] = jp;
  return summary.dump(2);
}

RunSummary summary_from_json_text(const std::string& text, const std::string& source) try {
  const json j = io::parse_json_strict(text, source);
  RunSummary s;
  s.scenario = scenario_from_run_json(j.at("scenario").dump(), source + ": scenario");
  s.simcar_version = j.value("simcar_version", "");  // "" in older summaries
  s.written_utc = j.value("written_utc", "");
  s.stats.simulated_time = j.at("simulated_time_s");
  s.wall_time_s = j.at("wall_time_s");
  s.stats.steps = j.at("steps");
  s.stats.evaluations = j.at("evaluations");
  s.stats.jacobians = j.at("jacobians");
  s.stats.fallback_steps = j.at("fallback_steps");
  s.track_length_ft = j.at("track_length_ft");
  s.superelevation_in = j.at("superelevation_in");
  s.steady_iterations = j.at("steady_state").at("iterations");
  s.steady_residual = j.at("steady_state").at("residual");
  const json& d = j.at("derailed");
  if (!d.is_null())
    s.stats.derailment = {true,
                          d.at("at_s"),
                          units::ft_to_in(d.at("at_ft").get<double>()),
                          d.at("axle"),
                          d.at("wheel") == "left",
                          d.at("overlap_in")};
  for (auto& m : s.measures) {
    const json& e = j.at("measures").at(m.name);
    m.peak = e.at("value");
    m.peak_at_ft = e.at("at_ft");
    m.peak_at_s = e.at("at_s");
    m.peak_axle = e.value("axle", 0);
    m.crossed = e.at("crossed");
    m.first_crossed_at_ft = e.at("first_crossed_at_ft").is_null() ? 0.0 : e.at("first_crossed_at_ft").get<double>();
    m.seen = true;
  }
  for (int k = 0; k < output::kCriteria; ++k) {
    const json& e = j.at("criteria").at(output::criteria_table()[static_cast<std::size_t>(k)].name);
    output::CriterionResult& r = s.criteria[static_cast<std::size_t>(k)];
    r.peak = number_or_nan(e.at("value"));
    r.threshold = e.at("threshold");
    r.peak_at = where_from(e.at("where"));
    r.longest_s = e.at("longest_excursion_s");
    r.longest_ft = e.at("longest_excursion_ft");
    r.tripped = e.at("tripped");
    if (r.tripped) r.tripped_at = where_from(e.at("first_tripped"));
    r.seen = true;
  }
  const auto& table = output::channel_table();
  for (int k = 0; k < output::kChannels; ++k) {
    const json& e = j.at("peaks").at(table[static_cast<std::size_t>(k)].name);
    ChannelPeak& p = s.peaks[static_cast<std::size_t>(k)];
    if (!e.at("max").is_null()) p.max = e.at("max");
    if (!e.at("min").is_null()) p.min = e.at("min");
    p.max_at_ft = e.at("max_at_ft");
    p.min_at_ft = e.at("min_at_ft");
  }
  return s;
} catch (const nlohmann::json::exception& e) {
  throw InputError(source, std::string("not a whole run summary (") + e.what() + ")");
}

RunSummary read_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the run summary");
  std::stringstream buf;
  buf << in.rdbuf();
  return summary_from_json_text(buf.str(), path);
}

}  // namespace simcar
