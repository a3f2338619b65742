// simcar verdicts DIR EXPECTED.json: the stated results against a study's output (run/expected.hpp).
#include <cstdio>
#include <memory>

#include "../cli.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct VerdictsArgs {
  std::string dir, expected;
};

int verdicts(const VerdictsArgs& a) {
  if (a.dir.empty() || a.expected.empty())
    throw InputError("verdicts", "usage: simcar verdicts STUDY_OUT_DIR EXPECTED.json");
  const auto rows = compare_stated_results(a.dir, a.expected);
  int agree = 0, differ = 0, changed = 0;
  std::printf("simcar %s: stated results of %s against %s\n", version_string(), a.expected.c_str(), a.dir.c_str());
  for (const auto& r : rows) {
    agree += r.verdict == "agrees";
    differ += r.verdict == "differs";
    const bool moved = r.verdict != r.expected_verdict;
    changed += moved;
    std::printf("  %-7s %-10s %s%s\n      report: %s; simcar: %s\n", r.section.c_str(), r.verdict.c_str(),
                r.statement.c_str(), moved ? ("   <-- CHANGED, expected " + r.expected_verdict).c_str() : "",
                r.report.c_str(), r.ours.c_str());
  }
  std::printf("\n  %d agree, %d differ, %zu rows; %d verdicts differ from the expected file\n", agree, differ,
              rows.size(), changed);
  return changed == 0 ? 0 : 5;
}

}  // namespace

Action add_verdicts(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "verdicts",
      "Compare a study's results with the stated results of an expected file; exit 5 when a verdict differs from "
      "the one the file records.");
  auto a = std::make_shared<VerdictsArgs>();
  app->add_option("STUDY_OUT_DIR", a->dir, "the output folder of the study")->type_name("");
  app->add_option("EXPECTED.json", a->expected, "the expected file (e.g. examples/studies/report.expected.json)")
      ->type_name("");
  return [a] { return verdicts(*a); };
}

}  // namespace simcar::cli
