// The report study's runs checked as a whole: verdicts that do not depend on the step.
// (Named "report ..." so that the sanitizer pass, which skips report tests, leaves them out.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "simcar/run/batch.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/study.hpp"

using namespace simcar;

namespace {

const std::string kStudy = std::string(SIMCAR_SOURCE_DIR) + "/examples/studies/report.json";

// what a run decides: failed, derailed (and where), each measure crossed or not
struct Verdict {
  bool failed = false;
  bool derailed = false;
  double derailed_at_ft = 0;
  std::array<bool, output::kMeasures> crossed{};
  std::array<bool, output::kMeasures> marginal{};
  std::string error;
};

Verdict verdict_of(const simcar::Scenario& s) {
  Verdict v;
  try {
    const simcar::RunResult r = simcar::run_scenario(s, {});
    v.derailed = r.stats.derailment.occurred;
    v.derailed_at_ft = r.stats.derailment.distance / 12.0;
    for (int k = 0; k < output::kMeasures; ++k) {
      v.crossed[k] = r.measures[k].crossed;
      v.marginal[k] = r.measures[k].marginal();
    }
  } catch (const NumericalError& e) {
    v.failed = true;
    v.error = e.what();
  }
  return v;
}

std::string describe(const Verdict& v) {
  if (v.failed) return "failed (" + v.error + ")";
  std::string out = v.derailed ? "derailed at " + std::to_string(v.derailed_at_ft) + " ft;" : "ran through;";
  for (int k = 0; k < output::kMeasures; ++k)
    if (v.crossed[k] || v.marginal[k])
      out += std::string(" ") + output::measure_table()[k].name + (v.marginal[k] ? " (marginal)" : "");
  return out;
}

}  // namespace

TEST_CASE("report runs: every verdict and derailment place is the same at the default step and at half of it",
          "[report][convergence]") {
  // SIMCAR_FULL_CONVERGENCE=1 also runs a quarter of the step (docs/testing.md)
  const bool quarter = std::getenv("SIMCAR_FULL_CONVERGENCE") != nullptr;
  const simcar::Study study = simcar::load_study(kStudy);
  const std::string dir = std::string(SIMCAR_SOURCE_DIR) + "/examples/studies";
  std::vector<double> factors{1.0, 0.5};
  if (quarter) factors.push_back(0.25);
  const int n = static_cast<int>(study.runs.size());
  std::vector<std::vector<Verdict>> verdicts(factors.size(), std::vector<Verdict>(study.runs.size()));
  simcar::parallel_for(n * static_cast<int>(factors.size()), 0, [&](int job) {
    const auto f = static_cast<std::size_t>(job / n), i = static_cast<std::size_t>(job % n);
    std::vector<std::string> set;
    for (const auto& [k, v] : study.runs[i].set) set.push_back(k + "=" + v);
    const std::string path = study.runs[i].scenario_path.empty() ? "" : dir + "/" + study.runs[i].scenario_path;
    simcar::Scenario s = simcar::load_scenario(path, set);
    s.dt_s *= factors[f];
    verdicts[f][i] = verdict_of(s);
  });
  int checked = 0, marginal = 0;
  for (std::size_t i = 0; i < study.runs.size(); ++i)
    for (std::size_t f = 1; f < factors.size(); ++f) {
      const Verdict &a = verdicts[0][i], &b = verdicts[f][i];
      INFO("run " << study.runs[i].id << ": default step: " << describe(a) << "; step x " << factors[f] << ": "
                  << describe(b));
      CHECK(a.failed == b.failed);
      CHECK(a.derailed == b.derailed);
      if (a.derailed && b.derailed) CHECK(std::fabs(a.derailed_at_ft - b.derailed_at_ft) <= 10.0);
      // a marginal verdict (within the measure's resolution of its threshold) may go either way
      if (!a.failed && !b.failed)
        for (int k = 0; k < output::kMeasures; ++k) {
          INFO("measure " << output::measure_table()[k].name);
          if (a.marginal[k] || b.marginal[k]) ++marginal;
          else CHECK(a.crossed[k] == b.crossed[k]);
        }
      ++checked;
    }
  std::printf("verdict convergence: %d runs compared at %zu steps; %d marginal verdicts (within the resolution of "
              "their threshold)\n",
              n, factors.size(), marginal);
  CHECK(checked == n * static_cast<int>(factors.size() - 1));
}
