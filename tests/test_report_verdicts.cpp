// The report study's runs checked as a whole: verdicts that do not depend on the step.
// (Named "report ..." so that the sanitizer pass, which skips report tests, leaves them out.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "simcar/run/batch.hpp"
#include "simcar/run/run.hpp"
#include "simcar/run/study.hpp"

using namespace simcar;

namespace {

const std::string kStudyDir = std::string(SIMCAR_SOURCE_DIR) + "/examples/studies";
const std::string kStudy = kStudyDir + "/report.json";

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

struct Variant {
  const char* name;
  double tolerance_factor, dt_s;
};

// every report run at each variant of its step (`integrator`: the study's own, or this one),
// each verdict against the first variant's
void check_verdicts_converge(const std::vector<Variant>& variants,
                             std::optional<integrate::Integrator> integrator = std::nullopt) {
  const simcar::Study study = simcar::load_study(kStudy);
  const auto scenario_of = [&](std::size_t i) {
    simcar::Scenario s = simcar::study_scenario(kStudyDir, study.runs[i].scenario_path, study.runs[i].set);
    if (integrator) s.integrator = *integrator;
    return s;
  };
  const int n = static_cast<int>(study.runs.size());
  for (std::size_t i = 0; i < study.runs.size(); ++i) REQUIRE(scenario_of(i).dt_s == 0.0);  // the default step
  std::vector<std::vector<Verdict>> verdicts(variants.size(), std::vector<Verdict>(study.runs.size()));
  simcar::parallel_for(n * static_cast<int>(variants.size()), 0, [&](int job) {
    const auto f = static_cast<std::size_t>(job / n), i = static_cast<std::size_t>(job % n);
    simcar::Scenario s = scenario_of(i);
    s.tolerance *= variants[f].tolerance_factor;
    s.dt_s = variants[f].dt_s;
    verdicts[f][i] = verdict_of(s);
  });
  int checked = 0, marginal = 0;
  for (std::size_t i = 0; i < study.runs.size(); ++i)
    for (std::size_t f = 1; f < variants.size(); ++f) {
      const Verdict &a = verdicts[0][i], &b = verdicts[f][i];
      INFO("run " << study.runs[i].id << ": default: " << describe(a) << "; " << variants[f].name << ": "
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
  std::printf("verdict convergence%s: %d runs compared at %zu settings; %d marginal verdicts (within the resolution "
              "of their threshold)\n",
              integrator ? (std::string(" (") + integrate::to_string(*integrator) + ")").c_str() : "", n,
              variants.size(), marginal);
  CHECK(checked == n * static_cast<int>(variants.size() - 1));
}

}  // namespace

TEST_CASE("report runs: every verdict and derailment place is the same at the default tolerance and at a tenth of it",
          "[report][convergence]") {
  // the default is the adaptive step (tolerance 1e-3); SIMCAR_FULL_CONVERGENCE=1 also runs the
  // fixed steps of 0.5 and 0.25 ms (docs/testing.md). A tolerance of 1e-5, or a fixed step of
  // 0.1 ms, is not a reference here: there the reduced model's folds end edge runs (T/32 and
  // T/33 at 1e-5; T/33 and x/6 at 0.1 ms; docs/reproduction.md).
  std::vector<Variant> variants{{"default", 1.0, 0.0}, {"tolerance x 0.1", 0.1, 0.0}};
  if (std::getenv("SIMCAR_FULL_CONVERGENCE") != nullptr) {
    variants.push_back({"fixed 0.5 ms", 1.0, 0.0005});
    variants.push_back({"fixed 0.25 ms", 1.0, 0.00025});
  }
  check_verdicts_converge(variants);
}

TEST_CASE("report runs on the full model: every verdict is the same with full-implicit at the default tolerance and "
          "at a tenth of it",
          "[report][convergence]") {
  // the full model (truck masses) by its default integrator, the NDF (measured: all 980 crossed
  // flags of the 140 runs the same at 1e-3 and 1e-4, as with full-trbdf2)
  check_verdicts_converge({{"default", 1.0, 0.0}, {"tolerance x 0.1", 0.1, 0.0}}, integrate::Integrator::full_implicit);
}
