// simcar track-check: the track of a scenario against 49 CFR 213 (track/part213.hpp); DIR/exceptions.json.
#include <cmath>
#include <cstdio>
#include <memory>

#include "../cli.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct TrackCheckArgs {
  std::string path, out, fra_class;
  std::vector<std::string> sets;
};

int track_check(const TrackCheckArgs& a) {
  int fra_class = 2;
  if (!a.fra_class.empty()) {
    const double c = parse_number(a.fra_class, "--class");
    if (c != std::floor(c) || c < 1 || c > 5) throw InputError("--class", "must be a whole number 1-5");
    fra_class = static_cast<int>(c);
  }
  const Scenario s = load_scenario(a.path, a.sets);
  const Prepared p(s);
  const track::CheckResult r = track::check(p.geometry, fra_class);
  std::printf("simcar %s: track of %s against 49 CFR 213, class %d\n%s", version_string(), s.name.c_str(), fra_class,
              track::to_table(r).c_str());
  if (!a.out.empty()) write_output(a.out, "exceptions.json", track::to_json(r));
  return 0;
}

}  // namespace

Action add_track_check(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "track-check",
      "The scenario's track against the geometry limits of 49 CFR 213 for class N; DIR/exceptions.json; exit 0 "
      "either way.");
  auto a = std::make_shared<TrackCheckArgs>();
  add_scenario(*app, a->path);
  add_value(*app, "--class", a->fra_class, "N", "the track class, 1-5 (default 2: 10-25 mph)");
  add_sets(*app, a->sets);
  add_value(*app, "--out", a->out, "DIR", "write DIR/exceptions.json");
  return [a] { return track_check(*a); };
}

}  // namespace simcar::cli
