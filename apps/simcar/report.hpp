#pragma once
/// \file report.hpp
/// The report of a study: DIR/report.html, one self-contained page (inline data, Chart.js and
/// the shared plotting of plot.js inlined, no network): the comparison with each stated result
/// of the 1983 report (rows of an expected file, run/expected.hpp) with a verdict, the
/// regenerated limit tables beside the report's, and the plots (time histories of any run with
/// its rail joints and other runs overlaid, peak force against gauge and friction, the
/// wheel-drop cross plot with the rail-restraint line, wavelength plots, roll against speed
/// rising and falling), each with zoom, a read-out under the cursor and CSV export
/// (docs/study.md "The report page").

#include <string>

namespace simcar {

/// Reads DIR/results.json and DIR/runs/*/ (as run_study writes them) and writes DIR/report.html.
/// With `expected_path` (an expected file, run/expected.hpp) the page opens with the comparison
/// of each stated result; without it, with the study's tables and plots alone. The runs'
/// summaries and time histories are read on `jobs` threads (0: one per core).
void write_report(const std::string& out_dir, const std::string& expected_path = "", int jobs = 0);

}  // namespace simcar
