// Tests of a study's parts (sharding), merge, inputs hashes for --resume, the output folder's
// lock and the columns of results.csv (run/study.hpp; docs/study.md).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "simcar/core/error.hpp"
#include "simcar/run/study.hpp"

using namespace simcar;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}
// a line of results.csv (no quoted fields but the last, an error message)
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.push_back(std::move(f)), f.clear();
    else
      f += c;
  }
  out.push_back(f);
  return out;
}
std::string host() {
  char name[256] = {0};
  gethostname(name, sizeof name - 1);
  return name;
}
// a folder with a scenario (short runs: one rail length of lead-in, one perturbed) and a study
// of a grid of 4 runs and a limit search on it
fs::path small_study(const std::string& name, double speed_mph = 15) {
  const fs::path base = fs::temp_directory_path() / name;
  fs::remove_all(base);
  fs::create_directories(base);
  std::ofstream(base / "s.json")
      << R"({"speed_mph": )" << speed_mph
      << R"(, "run_out_ft": 10, "track": {"lead_in_rail_lengths": 1, "perturbed_rail_lengths": 1}})";
  std::ofstream(base / "study.json") << R"({"name": "small",
    "grids": [{"id": "g", "scenario": "s.json", "vary": {"track.gauge_max_in": [57.5, 58.0], "track.curve_deg": [3, 8]}}],
    "limits": [{"id": "l", "scenario": "s.json", "vary": "track.gauge_max_in", "from": 56.5, "to": 59.0,
                "measure": "wheel_drop_with_rail_deflection", "tol": 0.5}]})";
  return base;
}
}  // namespace

TEST_CASE("sha256_hex: the FIPS 180-4 examples", "[study]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the padding takes a second block
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("assign_parts: longest first, each to the least loaded part", "[study]") {
  // by hand: 5 -> 1 (5), 4 -> 2 (4), 3 -> 2 (7), 3 -> 1 (8), 2 -> 2 (9), 1 -> 1 (9)
  CHECK(assign_parts({5, 4, 3, 3, 2, 1}, 2) == std::vector<int>{1, 2, 2, 1, 2, 1});
  CHECK(assign_parts({1, 1, 1}, 2) == std::vector<int>{1, 2, 1});  // ties: lower index, lower part
  CHECK(assign_parts({3}, 4) == std::vector<int>{1});              // more parts than items: some empty
  CHECK(assign_parts({}, 3).empty());
  CHECK_THROWS_AS(assign_parts({1}, 0), InputError);
}

TEST_CASE("study_costs: simulated time of a run, probes of a limit search", "[study]") {
  const fs::path base = small_study("simcar_test_costs");
  const Study st = load_study((base / "study.json").string());
  const auto c = study_costs(st, base.string());
  REQUIRE(c.size() == 5);
  // two rail lengths of 39 ft and 10 ft of run-out at 15 mph (264 in/s): (936 + 120) / 264 = 4 s
  for (int i = 0; i < 4; ++i) CHECK(c[static_cast<std::size_t>(i)] == Approx(4.0));
  // 2 ends + ceil(log2(2.5 / 0.5)) = 3 bisections, each a run of 4 s
  CHECK(c[4] == Approx(20.0));
  const auto parts = study_parts(st, base.string(), 2);
  CHECK(parts == std::vector<int>{2, 2, 2, 2, 1});  // the limit search (20 s) outweighs the 4 runs (16 s)
}

TEST_CASE("a study runs its items in one pool, the costliest first", "[study]") {
  // the small study: four runs of 4 s and a limit search of 20 s (study_costs, above). On one
  // thread the order is the pool's own: the limit search, then the runs (a sequence of runs
  // left for last would finish alone on one core while the others wait)
  const fs::path base = small_study("simcar_test_pool_order");
  const Study st = load_study((base / "study.json").string());
  std::vector<std::string> events;
  StudyOptions o;
  o.jobs = 1;
  o.limit_progress = [&](int done, int total) {
    events.push_back("limit " + std::to_string(done) + "/" + std::to_string(total));
  };
  const Progress runs = [&](int done, int total, int) {
    events.push_back("run " + std::to_string(done) + "/" + std::to_string(total));
  };
  CHECK(run_study(st, base.string(), (base / "out").string(), o, runs).failed == 0);
  CHECK(events == std::vector<std::string>{"limit 0/1", "limit 1/1", "run 1/4", "run 2/4", "run 3/4", "run 4/4"});
}

TEST_CASE("a study in parts, merged, equals one process, and the merge checks the parts", "[study]") {
  const fs::path base = small_study("simcar_test_shards");
  const Study st = load_study((base / "study.json").string());
  const fs::path one = base / "one", parts = base / "parts";
  StudyOptions o;
  o.jobs = 2;
  CHECK(run_study(st, base.string(), one.string(), o).failed == 0);
  StudyOptions m;
  m.merge = true;
  CHECK_THROWS_WITH(run_study(st, base.string(), parts.string(), m), Catch::Contains("has no manifest.json"));
  for (int k = 1; k <= 3; ++k) {
    StudyOptions p;
    p.jobs = 1;
    p.shard = k;
    p.shards = 3;
    const StudyOutcome r = run_study(st, base.string(), parts.string(), p);
    CHECK(r.runs + r.limits == (k == 1 ? 1 : 2));  // the limit search (20 s) alone, then 2 runs each
    CHECK(!fs::exists(parts / "results.csv"));     // a part writes no tables
  }
  const StudyOutcome r = run_study(st, base.string(), parts.string(), m);
  CHECK(r.parts == 3);
  CHECK(read(parts / "results.csv") == read(one / "results.csv"));
  CHECK(read(parts / "limits" / "l" / "limit.json") == read(one / "limits" / "l" / "limit.json"));
  // a part's manifest from another study is refused
  std::ofstream(base / "s.json", std::ios::app) << "\n";  // the scenario file's bytes change, not its meaning
  const Study changed = load_study((base / "study.json").string());
  CHECK_THROWS_WITH(run_study(changed, base.string(), parts.string(), m), Catch::Contains("made from another study"));
  CHECK_THROWS_WITH(run_study(st, base.string(), parts.string(), StudyOptions{0, false, 4, 3, false}),
                    Catch::Contains("is not a part K/N"));
}

TEST_CASE("resume reuses what its inputs hash matches and recomputes the rest", "[study]") {
  const fs::path base = small_study("simcar_test_resume_hash");
  const fs::path out = base / "out";
  const Study st = load_study((base / "study.json").string());
  StudyOptions o;
  o.jobs = 2;
  run_study(st, base.string(), out.string(), o);
  const std::string first = read(out / "results.csv");
  o.resume = true;
  StudyOutcome r = run_study(st, base.string(), out.string(), o);
  CHECK(r.runs_reused == 4);
  CHECK(r.limits_reused == 1);
  CHECK(read(out / "results.csv") == first);
  // a record of other inputs (here: its hash altered) is not reused
  const fs::path rec = out / "runs" / "g_3_57.5" / "study-row.json";
  REQUIRE(fs::exists(rec));
  std::string text = read(rec);
  text.replace(text.find("\"inputs_sha256\":\"") + 17, 4, "0000");
  std::ofstream(rec) << text;
  r = run_study(st, base.string(), out.string(), o);
  CHECK(r.runs_reused == 3);
  CHECK(read(out / "results.csv") == first);
  // the scenario file changed (another speed): every run and the limit search run again
  small_study("simcar_test_resume_hash", 14);
  const Study st14 = load_study((base / "study.json").string());
  r = run_study(st14, base.string(), out.string(), o);
  CHECK(r.runs == 4);
  CHECK(r.runs_reused == 0);
  CHECK(r.limits_reused == 0);
}

TEST_CASE("the output folder lock: a live holder refuses, a dead one is taken over", "[study]") {
  const fs::path base = small_study("simcar_test_lock");
  const fs::path out = base / "out";
  fs::create_directories(out / "shards" / "2");
  const Study st = load_study((base / "study.json").string());
  // a live process (pid 1 always is) of this host
  std::ofstream(out / ".simcar.lock") << "1 " << host() << "\n";
  CHECK_THROWS_WITH(run_study(st, base.string(), out.string(), StudyOptions{}),
                    Catch::Contains("in use by process 1") && Catch::Contains(".simcar.lock"));
  CHECK_THROWS_WITH(StudyLock(out.string(), 2), Catch::Contains("in use by process 1"));  // nor a part
  // a process of another host cannot be asked: refused too
  std::ofstream(out / ".simcar.lock") << "12345 another-host.example\n";
  CHECK_THROWS_WITH(StudyLock(out.string()), Catch::Contains("on another-host.example"));
  fs::remove(out / ".simcar.lock");
  // a part running refuses a whole study
  std::ofstream(out / "shards" / "2" / ".simcar.lock") << "1 " << host() << "\n";
  CHECK_THROWS_WITH(StudyLock(out.string()), Catch::Contains("shards/2/.simcar.lock"));
  fs::remove(out / "shards" / "2" / ".simcar.lock");
  // a process that has ended: its lock is taken over, and released at the end
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  std::ofstream(out / ".simcar.lock") << child << " " << host() << "\n";
  StudyOptions o;
  o.jobs = 2;
  CHECK(run_study(st, base.string(), out.string(), o).failed == 0);
  CHECK(!fs::exists(out / ".simcar.lock"));
  {
    const StudyLock held(out.string());
    CHECK(read(out / ".simcar.lock") == std::to_string(getpid()) + " " + host() + "\n");
    const StudyLock nested(out.string());  // this process again: shared
    CHECK(fs::exists(out / ".simcar.lock"));
  }
  CHECK(!fs::exists(out / ".simcar.lock"));
}

TEST_CASE("results.csv carries each run's scenario parameters and every measure's unit", "[study]") {
  const fs::path base = fs::temp_directory_path() / "simcar_test_results_columns";
  fs::remove_all(base);
  fs::create_directories(base);
  std::ofstream(base / "s.json")
      << R"({"run_out_ft": 10, "track": {"lead_in_rail_lengths": 1, "perturbed_rail_lengths": 1}})";
  std::ofstream(base / "study.json") << R"({"name": "columns",
    "runs": [{"id": "missing", "scenario": "nowhere.json"}],
    "grids": [{"id": "g", "scenario": "s.json", "vary": {"track.curve_deg": [8], "wheel_rail.mu": [0.375], "speed_mph": [12]}}]})";
  const Study st = load_study((base / "study.json").string());
  StudyOptions o;
  o.jobs = 1;
  CHECK(run_study(st, base.string(), (base / "out").string(), o).failed == 1);  // the missing scenario
  std::ifstream in(base / "out" / "results.csv");
  std::string header, line;
  std::getline(in, header);
  const std::vector<std::string> names = split(header);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    REQUIRE(it != names.end());
    return static_cast<std::size_t>(it - names.begin());
  };
  // no two columns share a name (speed_mph, set by the grid, is the parameter column only)
  for (std::size_t k = 0; k < names.size(); ++k) CHECK(std::count(names.begin(), names.end(), names[k]) == 1);
  // the parameters, after the varied fields, each name carrying its unit
  CHECK(header.rfind("id,status,track.curve_deg,wheel_rail.mu,curve_deg,curve_direction,speed_mph,balance_speed_mph,"
                     "superelevation_in,gauge_min_in,gauge_max_in,alignment_cusp_in,crosslevel_cusp_in,",
                     0) == 0);
  // every measure's value column carries its unit, as summary.json's "unit"
  for (const char* m : {"roll_exceeds_5deg_deg", "wheel_lift_lbf", "rail_climb_in", "wheel_drop_rigid_in",
                        "wheel_drop_with_rail_deflection_in", "wheel_drop_with_rail_deflection_all_axles_in"})
    CHECK(header.find(std::string(",") + m + ",") != std::string::npos);
  CHECK(header.find(",wheel_lift,") == std::string::npos);
  std::map<std::string, std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    const auto f = split(line);
    rows[f.at(0)] = f;
  }
  REQUIRE(rows.size() == 2);
  const auto& g = rows.begin()->first == "missing" ? rows.rbegin()->second : rows.begin()->second;
  REQUIRE(g.size() == names.size());
  CHECK(g[column("curve_deg")] == "8");
  CHECK(g[column("curve_direction")] == "right");
  CHECK(g[column("speed_mph")] == "12");
  CHECK(g[column("balance_speed_mph")] == "15");  // the balance speed stays the default's
  // balanced at 15 mph on 8 deg (R = 5729.58 / 8 ft = 8594.4 in): E = 2B v^2 / (g R)
  // = 58 x 264^2 / (386.09 x 8594.4) = 1.218 in
  CHECK(std::stod(g[column("superelevation_in")]) == Approx(1.218).epsilon(0.002));
  CHECK(g[column("gauge_min_in")] == "56.5");
  CHECK(g[column("gauge_max_in")] == "58");
  CHECK(g[column("alignment_cusp_in")] == "1.5");
  CHECK(g[column("crosslevel_cusp_in")] == "0");
  CHECK(g[column("rail_length_ft")] == "39");
  CHECK(g[column("joints")] == "staggered");
  CHECK(g[column("mu")] == "0.375");
  CHECK(g[column("wheel_rail_profile")] == "new");
  // App. C.4: V_static = (W_C + 2 truck weights) / 8 of the loaded hopper
  CHECK(std::stod(g[column("static_wheel_load_lbf")]) == Approx(32868.0).epsilon(0.001));
  CHECK(std::stod(g[column("wheel_lift_lbf")]) > 0.0);
  // the scenario that did not load: its parameters and measures are empty, its error last
  const auto& bad = rows.at("missing");
  CHECK(bad[column("status")] == "failed");
  CHECK(bad[column("curve_deg")].empty());
  CHECK(bad[column("wheel_lift_lbf")].empty());
  CHECK(bad.back().find("nowhere.json") != std::string::npos);
  // results.json: the same parameters by the same names
  const nlohmann::json j = nlohmann::json::parse(read(base / "out" / "results.json"));
  for (const auto& r : j.at("runs"))
    if (r.at("id") != "missing") {
      CHECK(r.at("parameters").at("curve_deg") == 8.0);
      CHECK(r.at("parameters").at("mu") == 0.375);
      CHECK(r.at("parameters").at("balance_speed_mph") == 15.0);
    }
  fs::remove_all(base);
}

TEST_CASE("resume after runs are added and reordered gives the tables of a fresh study", "[study]") {
  // the varied-field columns depend on the whole study: a reused record's row gets them from
  // the study as it is now (a resume once pasted the old line back, its values shifted a column
  // when a run with a new field was added, or swapped when two runs changed places)
  const fs::path base = small_study("simcar_test_resume_columns");
  const auto study = [&](const std::string& runs) {
    std::ofstream(base / "study.json") << R"({"name": "small", "runs": [)" << runs << "]}";
    return load_study((base / "study.json").string());
  };
  const std::string a = R"({"id": "A", "scenario": "s.json", "set": {"wheel_rail.mu": 0.4}})";
  const std::string b = R"({"id": "B", "scenario": "s.json", "set": {"track.crosslevel_cusp_in": 0.25}})";
  const std::string c = R"({"id": "C", "scenario": "s.json", "set": {"track.gauge_max_in": 57.5}})";
  StudyOptions o;
  o.jobs = 2;
  run_study(study(a + "," + b), base.string(), (base / "out").string(), o);
  o.resume = true;
  const Study now = study(b + "," + c + "," + a);
  const StudyOutcome r = run_study(now, base.string(), (base / "out").string(), o);
  CHECK(r.runs_reused == 2);
  o.resume = false;
  run_study(now, base.string(), (base / "fresh").string(), o);
  CHECK(read(base / "out" / "results.csv") == read(base / "fresh" / "results.csv"));
  // and the columns hold what their header says
  std::istringstream lines(read(base / "out" / "results.csv"));
  std::string header, row;
  std::getline(lines, header);
  const auto h = split(header);
  const auto col = [&](const std::string& name) { return std::find(h.begin(), h.end(), name) - h.begin(); };
  std::map<std::string, std::vector<std::string>> rows;
  while (std::getline(lines, row)) rows[split(row)[0]] = split(row);
  CHECK(rows.at("A")[static_cast<std::size_t>(col("wheel_rail.mu"))] == "0.4");
  CHECK(rows.at("A")[static_cast<std::size_t>(col("track.crosslevel_cusp_in"))].empty());
  CHECK(rows.at("B")[static_cast<std::size_t>(col("track.crosslevel_cusp_in"))] == "0.25");
  CHECK(rows.at("C")[static_cast<std::size_t>(col("track.gauge_max_in"))] == "57.5");
}

TEST_CASE("resume reruns a run whose profile or geometry file changed", "[study]") {
  const fs::path base = small_study("simcar_test_resume_files");
  const std::string profiles = std::string(SIMCAR_SOURCE_DIR) + "/examples/profiles/";
  fs::copy_file(profiles + "wheel-aar1b-new.csv", base / "wheel.csv");
  // a file a study's set names is relative to the study file, as its scenarios are
  std::ofstream(base / "study.json") << R"({"runs": [{"id": "p", "scenario": "s.json", "set": {
      "wheel_rail.law": "profile", "wheel_rail.wheel_profile_file": "wheel.csv"}}]})";
  const Study st = load_study((base / "study.json").string());
  StudyOptions o;
  o.resume = true;
  CHECK(run_study(st, base.string(), (base / "out").string(), o).runs_reused == 0);
  CHECK(run_study(st, base.string(), (base / "out").string(), o).runs_reused == 1);
  fs::copy_file(profiles + "wheel-aar1b-worn.csv", base / "wheel.csv", fs::copy_options::overwrite_existing);
  CHECK(run_study(st, base.string(), (base / "out").string(), o).runs_reused == 0);
}

TEST_CASE("a study's ids, sweeps and locks: duplicates refused, failed sweeps counted", "[study]") {
  const fs::path base = small_study("simcar_test_study_checks");
  // two limit searches of one id would write one limit.json (and share its temporary file)
  std::ofstream(base / "dup.json") << R"({"limits": [
      {"id": "l", "scenario": "s.json", "vary": "track.gauge_max_in", "from": 57, "to": 58, "measure": "rail_climb"},
      {"id": "l", "scenario": "s.json", "vary": "track.gauge_max_in", "from": 57, "to": 59, "measure": "rail_climb"}]})";
  CHECK_THROWS_WITH(load_study((base / "dup.json").string()),
                    Catch::Contains("limits[1].id") && Catch::Contains("used twice"));
  // a grid point's long id (its values) is cut, with a hash of the whole, so it names a folder
  std::ofstream(base / "long.json") << R"({"grids": [{"id": "g", "scenario": "s.json", "vary": {"description": [")"
                                    << std::string(300, 'x') << R"(", ")" << std::string(300, 'y') << R"("]}}]})";
  const Study lg = load_study((base / "long.json").string());
  REQUIRE(lg.runs.size() == 2);
  CHECK(lg.runs[0].id.size() == 200);
  CHECK(lg.runs[0].id != lg.runs[1].id);
  // an explicit id that long is refused, naming the entry
  std::ofstream(base / "longid.json") << R"({"runs": [{"id": ")" << std::string(300, 'z') << R"(", "scenario": "s.json"}]})";
  CHECK_THROWS_WITH(load_study((base / "longid.json").string()),
                    Catch::Contains("runs[0].id") && Catch::Contains("at most 200"));
  // a study built in code: its ids are checked as load_study's
  Study code;
  StudyRun bad;
  bad.id = "../escaped";
  bad.scenario_path = "s.json";
  code.runs.push_back(bad);
  CHECK_THROWS_AS(run_study(code, base.string(), (base / "code").string(), StudyOptions{}), InputError);
  CHECK_FALSE(fs::exists(base / "code" / "escaped"));  // where code/runs/../escaped would have been
  code.runs[0].id = "r";
  code.runs[0].set = {{"wheel_rail.law", "profile"}};  // not JSON text: a string needs its quotes
  CHECK_THROWS_WITH(run_study(code, base.string(), (base / "code").string(), StudyOptions{}),
                    Catch::Contains("wheel_rail.law") && Catch::Contains("not JSON text"));
  // a sweep that cannot run is a failure of the study
  std::ofstream(base / "sweep.json")
      << R"({"sweeps": [{"id": "w", "scenario": "nonexistent.json", "from": 10, "to": 12, "step": 1}]})";
  const StudyOutcome sw = run_study(load_study((base / "sweep.json").string()), base.string(),
                                    (base / "sweep-out").string(), StudyOptions{});
  CHECK(sw.failed == 1);
  REQUIRE(sw.failures.size() == 1);
  CHECK_THAT(sw.failures[0], Catch::StartsWith("sweeps/w: "));
  // another thread of this process holding the folder is refused; this thread's own is shared
  const StudyLock mine((base / "locked").string());
  const StudyLock nested((base / "locked").string());
  int refused = 0;
  std::thread([&] {
    for (int part : {0, 2}) {  // the whole study's lock, and a part's beside it
      try {
        const StudyLock other((base / "locked").string(), part);
      } catch (const InputError&) {
        ++refused;
      }
    }
  }).join();
  CHECK(refused == 2);
}
