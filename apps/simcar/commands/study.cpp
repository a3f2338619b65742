// simcar study: a study file's runs, grids, limit searches and sweeps (run/study.hpp), its tables
// and its report page (apps/simcar/report.cpp).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "../cli.hpp"
#include "../report.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct StudyArgs {
  std::string path, out, jobs, shard, precision;
  std::vector<std::string> sets;
  bool resume = false, merge = false;
};

int study(const StudyArgs& a) {
  StudyOptions so;
  so.resume = a.resume;
  so.merge = a.merge;
  if (!a.jobs.empty()) so.jobs = parse_jobs(a.jobs);
  if (!a.precision.empty()) so.precision = parse_precision(a.precision);
  if (!a.shard.empty()) {  // K/N: part K of N
    const std::string& v = a.shard;
    char *end = nullptr, *end2 = nullptr;
    const long k = std::strtol(v.c_str(), &end, 10);
    const long n = *end == '/' ? std::strtol(end + 1, &end2, 10) : 0;
    if (*end != '/' || end == v.c_str() || end2 == end + 1 || *end2 != '\0' || k < 1 || n < k || n > 100000)
      throw InputError("--shard", "'" + v.substr(0, 40) + "' is not K/N with 1 <= K <= N <= 100000 (e.g. 3/16)");
    so.shard = static_cast<int>(k);
    so.shards = static_cast<int>(n);
  }
  if (a.path.empty()) throw InputError("STUDY.json", "simcar study needs a study file");
  if (a.out.empty()) throw InputError("--out", "simcar study needs --out DIR");
  if (so.merge && (so.shards > 0 || so.resume)) throw InputError("--merge", "takes neither --shard nor --resume");
  const std::string& out = a.out;
  std::vector<std::pair<std::string, std::string>> sets;
  for (const auto& kv : a.sets) sets.push_back(parse_set(kv));
  const Study st = with_sets(load_study(a.path), sets);
  const std::string dir = std::filesystem::path(a.path).parent_path().string();
  const std::string expected =
      st.expected.empty() ? "" : (std::filesystem::path(dir.empty() ? "." : dir) / st.expected).string();
  const auto start = std::chrono::steady_clock::now();
  std::printf("simcar %s: study %s: %zu runs, %zu limit searches\n", version_string(), st.name.c_str(), st.runs.size(),
              st.limits.size());
  std::fflush(stdout);
  ProgressLine line;
  const auto left = [&](int done, int total) { return done > 0 ? line.elapsed() / done * (total - done) : 0.0; };
  const auto progress = [&](int done, int total, int failed) {
    char text[128];
    std::snprintf(text, sizeof text, "  %d/%d runs, %d failed, about %.0f s left", done, total, failed,
                  left(done, total));
    line.show(text, done == total);
    if (done == total) line.finish();
  };
  // the limit searches (costlier than a run) start first in the study's pool: their clock
  // starts with the study's; a run's estimate counts from the start too, so it is high at first
  std::chrono::steady_clock::time_point limits_start{};
  so.limit_progress = [&](int done, int total) {
    const auto now = std::chrono::steady_clock::now();
    if (done == 0) limits_start = now;
    const double spent = std::chrono::duration<double>(now - limits_start).count();
    char text[128];
    if (done == 0)
      std::snprintf(text, sizeof text, "  0/%d limit searches", total);
    else
      std::snprintf(text, sizeof text, "  %d/%d limit searches, about %.0f s left", done, total,
                    spent / done * (total - done));
    line.show(text, done == 0 || done == total);
    if (done == total) line.finish();
  };
  // the lock is held until the page is written too
  const StudyLock lock(out, so.shards > 0 ? so.shard : 0);
  const StudyOutcome o = [&] {
    try {
      return run_study(st, dir.empty() ? "." : dir, out, so, progress);
    } catch (...) {
      line.finish();
      throw;
    }
  }();
  line.finish();
  for (const std::string& f : o.failures) std::fprintf(stderr, "  failed: %s\n", f.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (so.resume)
    std::printf(
        "  reused %d of %d runs, %d of %d limit searches and %d of %d sweeps (inputs unchanged); ran the rest\n",
        o.runs_reused, o.runs, o.limits_reused, o.limits, o.sweeps_reused, o.sweeps);
  if (so.shards > 0) {
    // a part exits 0 when it is complete, failed runs or not (they are rows of the tables): the
    // merge, which a scheduler starts only after every part succeeded, reports them
    std::printf(
        "  part %d of %d: %d runs, %d limit searches, %d sweeps done in %.1f s, %d failed; wrote "
        "%s/shards/%d/manifest.json\n",
        so.shard, so.shards, o.runs, o.limits, o.sweeps, wall, o.failed, out.c_str(), so.shard);
    return 0;
  }
  // the page is the command's (apps/simcar/report.cpp); the library writes the results. The
  // page of the tables before goes first: should the new one not be written, no page is left
  // that shows other results than results.csv and results.json
  std::error_code ec;
  std::filesystem::remove(std::filesystem::path(out) / "report.html", ec);
  write_report(out, expected, so.jobs);
  if (so.merge) std::printf("  merged %d parts\n", o.parts);
  std::printf("  done in %.1f s, %d failed; wrote %s/results.csv and %s/results.json\n", wall, o.failed, out.c_str(),
              out.c_str());
  return o.failed == 0 ? 0 : 4;
}

}  // namespace

Action add_study(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "study",
      "Run a study (lists, grids, limit searches, sweeps; docs/study.md) into DIR: results.csv, results.json, "
      "report.html.");
  auto a = std::make_shared<StudyArgs>();
  app->add_option("STUDY.json", a->path, "the study file")->type_name("");
  add_value(*app, "--out", a->out, "DIR", "the output folder (needed)");
  add_value(*app, "--jobs", a->jobs, "N", "parallel runs, 1-1024 (default: one per core)");
  app->add_flag("--resume", a->resume, "reuse every run, limit search and sweep whose inputs are unchanged");
  add_value(*app, "--shard", a->shard, "K/N", "run part K of N only (DIR/shards/K/manifest.json; no tables)");
  app->add_flag("--merge", a->merge, "write the tables from the parts of a sharded study (runs nothing)");
  add_value(*app, "--precision", a->precision, "N",
            "significant digits of each number in the runs' timeseries.csv, 1-17 (default 6; a part, its merge "
            "and a resume must give the same)");
  add_value(*app, "--set", a->sets, "PATH=VALUE",
            "set a scenario field in every run, limit search and sweep, over the file's own settings (repeatable; "
            "a part, its merge and a resume must give the same)");
  return [a] { return study(*a); };
}

}  // namespace simcar::cli
