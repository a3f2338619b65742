#pragma once
/// \file expected.hpp
/// The report's stated results as data: each row of an expected file
/// (examples/studies/report.expected.json) names a statement of the 1983 report, the quantity
/// of a study that answers it, how to compare, and the verdict simcar gave when the row was last
/// reviewed. One generic function evaluates every row against a study's results; the report
/// page lays the rows out and `simcar verdicts` checks them (a changed verdict fails CI until the
/// expected file changes with the reason).
///
/// A row:
///   { "section": "5.3", "statement": "...", "report": "about 0.34",
///     "quantity": {...}, "compare": {...}, "verdict": "agrees", "reading": "..." }
/// quantity (one of):
///   {"run": ID, "peak": CHANNEL, "of": "max"|"min"}      a channel's peak in one run
///   {"run": ID, "measure": NAME, "field": "value"|"crossed"}
///   {"limit": ID}                                         a limit search's critical value
///   {"runs": [IDs], ...as above..., "aggregate": "max"|"min"|"all"|"any"}
///   {"runs": [IDs], "measure": NAME, "aggregate": "argmax", "by": "speed_mph"}
///   {"limits": [IDs], "aggregate": "min"|"max"}
/// compare (one of):
///   {"kind": "near", "value": V, "tolerance": T}          |q - V| <= T
///   {"kind": "relative", "value": V, "tolerance": T}      |q / V - 1| <= T
///   {"kind": "equals", "value": true|false}
///   {"kind": "below", "value": V}                          q < V
///   {"kind": "within", "low": A, "high": B}                A < q < B
///   {"kind": "band", "value": V, "below": A, "step": S}   V - A <= q < V + S (the report's steps)
///   {"kind": "calibrated"}                                 shown; the verdict is "calibrated"

#include <string>
#include <vector>

namespace simcar {

struct StatedResult {
  std::string section, statement, report, ours;
  std::string verdict;           ///< agrees, differs, calibrated, or n/a (not in this study)
  std::string expected_verdict;  ///< the verdict the expected file records
  std::string note;              ///< the row's reading, and the difference where there is one
  std::string before, before_verdict;  ///< an earlier version's value and verdict ("before"), if recorded
};

/// Checks the form of every row of `expected_path` (the keys above, the names of channels and
/// measures, each compare's numbers) without a study: InputError naming the file, the row and
/// the key. `simcar study` calls it before the first run, so that a mistake in the file does not
/// wait for the study to finish.
void check_expected_file(const std::string& expected_path);

/// Evaluates every row of `expected_path` against the study in `out_dir` (results.json and
/// runs/<id>/summary.json as run_study writes them). Throws InputError for a malformed row (as
/// check_expected_file) or a results.json that is not a study's.
std::vector<StatedResult> compare_stated_results(const std::string& out_dir, const std::string& expected_path);

}  // namespace simcar
