// run/summary.hpp and run/recorder.hpp: summary.json written and read in one place; the
// recorder sees what run_scenario records; channels by name.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/summary.hpp"

using namespace simcar;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}
}  // namespace

TEST_CASE("summary.json reads back to the same summary, text for text", "[summary]") {
  const fs::path dir = fs::temp_directory_path() / "simcar_test_summary";
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir.string();
  // a short run that crosses measures (1 in low joints rock the car) and derails nothing
  const RunResult r = run_scenario(load_scenario("", {"track.perturbed_rail_lengths=2", "track.crosslevel_cusp_in=1"}), opt);
  const std::string text = slurp(dir / "summary.json");
  CHECK(text == summary_json_text(r) + "\n");
  const RunSummary back = read_summary((dir / "summary.json").string());
  CHECK(summary_json_text(back) == summary_json_text(r));
  CHECK(back.peak(output::Channel::axle1_left_lateral_force_lbf).max == r.peak_axle1_left_force_lbf);
  CHECK(back.stats.steps == r.stats.steps);
  CHECK(back.stats.steps > 0);
  CHECK(to_json_string(back.scenario) == to_json_string(r.scenario));
  // a damaged or foreign file is an InputError naming it, never a crash or a half summary
  std::ofstream(dir / "cut.json") << text.substr(0, text.size() / 2);
  CHECK_THROWS_WITH(read_summary((dir / "cut.json").string()), Catch::Contains("cut.json"));
  CHECK_THROWS_WITH(summary_from_json_text(R"({"scenario": {}})", "x.json"),
                    Catch::Contains("x.json") && Catch::Contains("not a whole run summary"));
  CHECK_THROWS_AS(read_summary((dir / "missing.json").string()), InputError);
}

TEST_CASE("the run's observer sees every sample with the channels the peaks come from", "[summary]") {
  RunOptions opt;
  output::Channels largest{};
  largest.fill(-1e300);
  long samples = 0;
  opt.observer = [&](const integrate::Sample&, const output::Channels& c) {
    ++samples;
    for (std::size_t k = 0; k < c.size(); ++k) largest[k] = std::max(largest[k], c[k]);
  };
  const RunResult r = run_scenario(load_scenario("", {"track.perturbed_rail_lengths=1"}), opt);
  CHECK(samples == r.stats.steps + 1);  // t = 0 and every step (reduced-newton observes each step)
  for (int k = 0; k < output::kChannels; ++k) CHECK(largest[static_cast<std::size_t>(k)] == r.peaks[static_cast<std::size_t>(k)].max);
}

TEST_CASE("channels are named by one list: the enum, the table and the lookup agree", "[summary]") {
  const auto& table = output::channel_table();
  CHECK(std::string(table[output::ix(output::Channel::body_lateral_in)].name) == "body_lateral_in");
  CHECK(output::ix(output::Channel::axle1_left_lateral_force_lbf) == 32);  // App. C.5 channel 33
  CHECK(output::ix(output::Channel::axle1_left_force_per_drop_distance_lbf_per_in) == 86);  // channel 87
  for (int k = 0; k < output::kChannels; ++k)
    CHECK(output::ix(output::channel_from_name(table[static_cast<std::size_t>(k)].name)) == static_cast<std::size_t>(k));
  CHECK_THROWS_WITH(output::channel_from_name("axle9_force", "--channels"),
                    Catch::Contains("--channels") && Catch::Contains("axle9_force"));
}
