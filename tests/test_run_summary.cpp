// run/summary.hpp and run/recorder.hpp: summary.json written and read in one place, with its
// version and time stamp; the recorder sees what run_scenario records; timeseries.csv's digits;
// channels by name.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "simcar/core/error.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/summary.hpp"
#include "simcar/version.hpp"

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
  const RunResult r =
      run_scenario(load_scenario("", {"track.perturbed_rail_lengths=2", "track.crosslevel_cusp_in=1"}), opt);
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
  for (const char* dt : {"dt_s=0", "dt_s=0.0005"}) {
    RunOptions opt;
    output::Channels largest{};
    largest.fill(-1e300);
    long samples = 0;
    opt.observer = [&](const integrate::Sample&, const output::Channels& c) {
      ++samples;
      for (std::size_t k = 0; k < c.size(); ++k) largest[k] = std::max(largest[k], c[k]);
    };
    const RunResult r = run_scenario(load_scenario("", {"track.perturbed_rail_lengths=1", dt}), opt);
    INFO(dt);
    if (r.scenario.dt_s > 0.0) CHECK(samples == r.stats.steps + 1);  // t = 0 and every step
    else CHECK(samples > r.stats.steps + 1);  // t = 0, every step and the output times between steps
    for (int k = 0; k < output::kChannels; ++k)
      CHECK(largest[static_cast<std::size_t>(k)] == r.peaks[static_cast<std::size_t>(k)].max);
  }
}

TEST_CASE("channels are named by one list: the enum, the table and the lookup agree", "[summary]") {
  const auto& table = output::channel_table();
  CHECK(std::string(table[output::ix(output::Channel::body_lateral_in)].name) == "body_lateral_in");
  CHECK(output::ix(output::Channel::axle1_left_lateral_force_lbf) == 32);                   // App. C.5 channel 33
  CHECK(output::ix(output::Channel::axle1_left_force_per_drop_distance_lbf_per_in) == 86);  // channel 87
  for (int k = 0; k < output::kChannels; ++k)
    CHECK(output::ix(output::channel_from_name(table[static_cast<std::size_t>(k)].name)) ==
          static_cast<std::size_t>(k));
  CHECK_THROWS_WITH(output::channel_from_name("axle9_force", "--channels"),
                    Catch::Contains("--channels") && Catch::Contains("axle9_force"));
}

TEST_CASE("a derailed run's summary counts the steps and evaluations it took", "[summary]") {
  // 3.5 in cusps on a 15 deg curve at 25 mph with mu 1.0: the lead outer wheel climbs
  const fs::path dir = fs::temp_directory_path() / "simcar_test_summary_derailed";
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir.string();
  const RunResult r =
      run_scenario(load_scenario("", {"track.gauge_max_in=60", "wheel_rail.mu=1.0", "track.curve_deg=15",
                                      "speed_mph=25", "track.perturbed_rail_lengths=3"}),
                   opt);
  REQUIRE(r.stats.derailment.occurred);
  const RunSummary back = read_summary((dir / "summary.json").string());
  CHECK(back.stats.derailment.occurred);
  CHECK(back.stats.derailment.axle == 1);
  CHECK(back.stats.derailment.overlap >= integrate::kDerailedOverlapIn);
  CHECK(back.stats.steps == r.stats.steps);
  CHECK(back.stats.steps > 100);  // about 2.2 s: 177 adaptive steps, 4,400 at a fixed 0.5 ms
  CHECK(back.stats.evaluations > back.stats.steps);
  CHECK(back.stats.simulated_time == Approx(back.stats.derailment.time));
}

namespace {
// the comma-separated fields of a line
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}
}  // namespace

TEST_CASE("timeseries.csv writes each number with RunOptions::precision significant digits", "[summary]") {
  const fs::path dir = fs::temp_directory_path() / "simcar_test_precision";
  fs::remove_all(dir);
  const Scenario s = load_scenario("", {"track.lead_in_rail_lengths=0", "track.perturbed_rail_lengths=1"});
  RunOptions opt;
  opt.out_dir = (dir / "p17").string();
  opt.precision = 17;
  run_scenario(s, opt);
  opt.out_dir = (dir / "p6").string();
  CHECK(RunOptions{}.precision == 6);  // the default
  opt.precision = 6;
  run_scenario(s, opt);
  std::ifstream full(dir / "p17" / "timeseries.csv"), six(dir / "p6" / "timeseries.csv");
  std::string a, b;
  std::getline(full, a);
  std::getline(six, b);
  CHECK(a == b);  // the same header
  long numbers = 0, shorter = 0;
  while (std::getline(full, a)) {
    REQUIRE(std::getline(six, b));
    const auto fa = fields(a), fb = fields(b);
    REQUIRE(fa.size() == fb.size());
    for (std::size_t k = 0; k < fa.size(); ++k) {
      // 17 digits read back to the very double the run computed; 6 digits are that double as
      // printf's %.6g writes it (the same deterministic run)
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.6g", std::strtod(fa[k].c_str(), nullptr));
      REQUIRE(fb[k] == buf);
      shorter += fb[k].size() < fa[k].size();
      ++numbers;
    }
  }
  CHECK_FALSE(std::getline(six, b));
  CHECK(numbers > 10000);
  CHECK(shorter > numbers / 2);
  // out of range: an InputError naming the field, before anything is written
  for (int bad : {0, 18}) {
    opt.out_dir = (dir / "bad").string();
    opt.precision = bad;
    CHECK_THROWS_WITH(run_scenario(s, opt),
                      Catch::Contains("precision") && Catch::Contains(std::to_string(bad)) && Catch::Contains("1-17"));
    CHECK_FALSE(fs::exists(dir / "bad"));
  }
  fs::remove_all(dir);
}

TEST_CASE("summary.json carries the simcar version and when it was made, read back as written", "[summary]") {
  const RunResult r = run_scenario(load_scenario("", {"track.perturbed_rail_lengths=1"}), {});
  CHECK(r.simcar_version == version_string());
  // ISO 8601 UTC to the second, e.g. 2026-12-17T11:02:03Z
  REQUIRE(r.written_utc.size() == 20);
  for (std::size_t k : {4u, 7u}) CHECK(r.written_utc[k] == '-');
  CHECK(r.written_utc[10] == 'T');
  CHECK(r.written_utc[13] == ':');
  CHECK(r.written_utc[16] == ':');
  CHECK(r.written_utc[19] == 'Z');
  CHECK(r.written_utc.substr(0, 2) == "20");
  const std::string text = summary_json_text(r);
  const RunSummary back = summary_from_json_text(text, "s.json");
  CHECK(back.simcar_version == r.simcar_version);
  CHECK(back.written_utc == r.written_utc);
  CHECK(summary_json_text(back) == text);
  // a summary written before these fields existed still reads (both empty)
  auto j = nlohmann::json::parse(text);
  j.erase("simcar_version");
  j.erase("written_utc");
  const RunSummary old = summary_from_json_text(j.dump(), "old.json");
  CHECK(old.simcar_version.empty());
  CHECK(old.written_utc.empty());
  CHECK(old.peak(output::Channel::axle1_left_lateral_force_lbf).max == r.peak_axle1_left_force_lbf);
}
