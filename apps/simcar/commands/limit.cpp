// simcar limit: the critical value of a field for a derailment measure, by bisection
// (find_limit, run/study.hpp); DIR/limit.json.
#include <cmath>
#include <cstdio>
#include <memory>

#include "../cli.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct LimitArgs {
  std::string path, out, vary, from, to, measure, tol;
  std::vector<std::string> sets;
  bool whole_runs = false;
};

int limit(const LimitArgs& a) {
  LimitSearch s;
  s.id = "limit";
  s.scenario_path = a.path;
  s.vary = a.vary;
  s.measure = a.measure;
  if (!a.from.empty()) s.from = parse_number(a.from, "--from");
  if (!a.to.empty()) s.to = parse_number(a.to, "--to");
  if (!a.tol.empty()) s.tol = parse_number(a.tol, "--tol");
  s.whole_runs = a.whole_runs;
  for (const auto& kv : a.sets) s.set.push_back(parse_set(kv));
  if (s.vary.empty()) throw InputError("--vary", "needed: the dotted path of the field to vary");
  if (a.from.empty() || a.to.empty()) throw InputError("--from/--to", "both ends of the range are needed");
  if (!(s.tol > 0.0)) throw InputError("--tol", "must be > 0");
  measure_index(s.measure);
  {  // every --set path must exist before the first run
    std::vector<std::string> sets;
    for (const auto& [k, v] : s.set) sets.push_back(k + "=" + v);
    (void)load_scenario(s.scenario_path, sets);
  }
  // about 2 + log2(range / tol) probes (find_limit: both ends, then halving)
  const double expected = 2.0 + std::ceil(std::log2(std::max(std::fabs(s.to - s.from) / s.tol, 1.0)));
  ProgressLine line;
  int probes = 0;
  const auto on_probe = [&](const LimitProbe& p) {
    char text[160];
    std::snprintf(text, sizeof text, "  probe %d of about %.0f: %s = %g, %s = %.4g, %.0f s", ++probes,
                  std::min(expected, 202.0), s.vary.c_str(), p.value, s.measure.c_str(), p.measure, line.elapsed());
    line.show(text, true);
  };
  const LimitResult r = [&] {
    try {
      return find_limit(s, ".", line.active() ? on_probe : std::function<void(const LimitProbe&)>{});
    } catch (...) {
      line.clear();
      throw;
    }
  }();
  line.clear();
  std::printf("simcar %s: limit of %s for %s\n", version_string(), s.vary.c_str(), s.measure.c_str());
  for (const auto& p : r.probes) {
    std::printf("  %s = %-10g %s = %-10.4g %s\n", s.vary.c_str(), p.value, s.measure.c_str(), p.measure,
                p.crossed ? "crossed" : "not crossed");
    if (!p.failed_after_crossing.empty())
      std::printf("    (crossed, then the run failed: %s)\n", p.failed_after_crossing.c_str());
    if (p.stopped_at_ft) std::printf("    (stopped where it crossed, at %.1f ft)\n", *p.stopped_at_ft);
  }
  if (r.critical_value)
    std::printf("  critical value: %.4g (bracket %.4g to %.4g)\n", *r.critical_value, r.bracket_low, r.bracket_high);
  else
    std::printf("  no critical value in [%g, %g]: %s\n", s.from, s.to, r.note.c_str());
  if (!a.out.empty()) write_output(a.out, "limit.json", limit_json_text(r));
  return 0;
}

}  // namespace

Action add_limit(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "limit", "The critical value of FIELD for a derailment measure, by bisection between A and B.");
  auto a = std::make_shared<LimitArgs>();
  add_scenario(*app, a->path);
  add_value(*app, "--vary", a->vary, "FIELD", "the dotted path of the field to vary (needed)");
  add_value(*app, "--from", a->from, "A", "one end of the range (needed)");
  add_value(*app, "--to", a->to, "B", "the other end (needed)");
  std::string measures;  // from the measure table, so that the help names every measure
  for (const auto& m : output::measure_table()) measures += (measures.empty() ? "" : ", ") + std::string(m.name);
  add_value(*app, "--measure", a->measure, "NAME", "one of " + measures);
  add_value(*app, "--tol", a->tol, "T", "stop when the bracket is narrower than this");
  app->add_flag("--whole-runs", a->whole_runs,
                "run every probe to its end (each probe's measure is then the whole run's peak; by default a probe "
                "stops where its measure is first crossed, which gives the same limit)");
  add_sets(*app, a->sets);
  add_value(*app, "--out", a->out, "DIR", "write DIR/limit.json");
  return [a] { return limit(*a); };
}

}  // namespace simcar::cli
