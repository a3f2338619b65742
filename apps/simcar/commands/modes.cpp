// simcar modes: the linear model's modes at each speed (model/modes.hpp); DIR/modes.json.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../cli.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct ModesArgs {
  std::string path, out, speed_range, rail_length;
  std::vector<std::string> sets;
};

int modes(const ModesArgs& a) {
  const std::vector<std::string>& sets = a.sets;
  const std::string& path = a.path;
  const std::string& out = a.out;
  double from = -1, to = -1, step = 1, rail_ft = -1;
  if (!a.speed_range.empty()) {
    const std::string& v = a.speed_range;
    double x[3] = {0, 0, 1};
    int n = 0;
    std::stringstream ss(v);
    for (std::string item; std::getline(ss, item, ':'); ++n) {
      if (n == 3) throw InputError("--speed-range", "'" + v + "' is not A:B or A:B:STEP (mph): it has more parts");
      char* end = nullptr;
      x[n] = std::strtod(item.c_str(), &end);
      if (end == item.c_str() || *end != '\0' || !std::isfinite(x[n]))
        throw InputError("--speed-range", "'" + v + "' is not A:B or A:B:STEP (mph)");
    }
    if (n < 2 || !(x[0] > 0) || x[1] < x[0] || !(x[2] > 0) || (x[1] - x[0]) / x[2] > 1000)
      throw InputError("--speed-range", "'" + v + "': needs 0 < A <= B and STEP > 0 (at most 1000 speeds), mph");
    from = x[0], to = x[1], step = x[2];
  }
  if (!a.rail_length.empty()) {
    rail_ft = parse_number(a.rail_length, "--rail-length");
    require_in_range("--rail-length", rail_ft, 1.0, 400.0, "ft");
  }
  const Scenario base = load_scenario(path, sets);
  if (from < 0) from = to = base.speed_mph;
  if (rail_ft < 0) rail_ft = base.track.rail_length_ft;
  std::printf(
      "simcar %s: modes of the linear model (small-motion slopes; friction slipping: snubbers and\n"
      "  centreplate at zero slope), massless trucks as in the report; resonance speed = f x %g ft rail\n",
      version_string(), rail_ft);
  nlohmann::json speeds = nlohmann::json::array();
  for (double v = from; v <= to + 1e-9; v += step) {
    std::vector<std::string> set = sets;
    set.push_back("speed_mph=" + number_text(v));
    const Scenario s = load_scenario(path, set);
    const Prepared p(s);
    nlohmann::json entry = {{"speed_mph", v}};
    for (bool slipping : {false, true}) {
      model::ModalOptions o;
      o.friction_slipping = slipping;
      const auto ms = model::modes(p.model, o);
      std::printf("\n  %g mph, %s\n  %9s %8s %13s  %s\n", v, slipping ? "friction slipping" : "small-motion slopes",
                  "f, Hz", "damping", "speed, mph", "dominant coordinates");
      nlohmann::json list = nlohmann::json::array();
      for (const auto& m : ms) {
        const double speed = units::in_s_to_mph(m.frequency_hz * units::ft_to_in(rail_ft));
        std::string dom;
        nlohmann::json jd = nlohmann::json::array();
        for (const auto& d : m.dominant) {
          char buf[80];
          std::snprintf(buf, sizeof buf, "%s%s %.0f%%", dom.empty() ? "" : ", ", model::dof_name(d.coordinate),
                        100.0 * d.share);
          dom += buf;
          jd.push_back({{"coordinate", model::dof_name(d.coordinate)}, {"share", d.share}});
        }
        if (m.frequency_hz > 0.0 && m.frequency_hz < 30.0)
          std::printf("  %9.3f %8.3f %13.1f  %s\n", m.frequency_hz, m.damping_ratio, speed, dom.c_str());
        list.push_back({{"frequency_hz", m.frequency_hz},
                        {"damping_ratio", m.damping_ratio},
                        {"eigenvalue", {m.real, m.imag}},
                        {"resonance_speed_mph", m.frequency_hz > 0.0 ? nlohmann::json(speed) : nlohmann::json(nullptr)},
                        {"dominant", jd}});
      }
      entry[slipping ? "friction_slipping" : "small_motion"] = list;
    }
    speeds.push_back(entry);
  }
  std::printf("\n  (oscillatory modes below 30 Hz shown; aperiodic ones in modes.json)\n");
  if (!out.empty()) {
    const nlohmann::json doc = {{"simcar_version", version_string()},
                                {"scenario", nlohmann::json::parse(to_json_string(base))},
                                {"rail_length_ft", rail_ft},
                                {"speeds", speeds}};
    write_output(out, "modes.json", doc.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

Action add_modes(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "modes",
      "The car's modes (linear model, small-motion slopes and friction slipping) and the speed at which a rail "
      "length excites each; DIR/modes.json.");
  auto a = std::make_shared<ModesArgs>();
  add_scenario(*app, a->path);
  add_value(*app, "--speed-range", a->speed_range, "A:B:STEP", "speeds, mph (default: the scenario's)");
  add_value(*app, "--rail-length", a->rail_length, "FT", "the rail length of the resonance speeds, 1-400 ft");
  add_sets(*app, a->sets);
  add_value(*app, "--out", a->out, "DIR", "write DIR/modes.json");
  return [a] { return modes(*a); };
}

}  // namespace simcar::cli
