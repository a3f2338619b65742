#pragma once
/// \file summary.hpp
/// What a run gives, as one struct (Model/Data's pattern for results): the scenario as run,
/// the integrator's statistics, whether and where the car derailed, the report's measures,
/// today's criteria and every channel's peaks. summary.json is this struct, written and read
/// in one place (summary.cpp); studies, resume, the stated results and the report page read
/// runs through it.

#include <array>
#include <limits>
#include <string>

#include "simcar/integrate/simulate.hpp"
#include "simcar/output/channels.hpp"
#include "simcar/output/criteria.hpp"
#include "simcar/output/measures.hpp"
#include "simcar/scenario/scenario.hpp"

namespace simcar {

/// A channel's largest and least value over a run, and where (axle 1's distance, ft).
struct ChannelPeak {
  double max = -std::numeric_limits<double>::infinity();
  double max_at_ft = 0;
  double min = std::numeric_limits<double>::infinity();
  double min_at_ft = 0;
  void observe(double v, double at_ft) {
    if (v > max) max = v, max_at_ft = at_ft;
    if (v < min) min = v, min_at_ft = at_ft;
  }
};

struct RunSummary {
  Scenario scenario;           ///< the scenario as run (every field)
  std::string simcar_version;  ///< of the library that ran it (version_string()); "" in older files
  std::string written_utc;     ///< when it was made, ISO 8601 UTC ("2026-12-17T11:02:03Z"); "" in older files
  integrate::RunStats stats;
  double wall_time_s = 0;
  double track_length_ft = 0;
  double superelevation_in = 0;  ///< the design elevation the track was built with
  int steady_iterations = 0;     ///< of the steady curving solve at the start (0 when continued)
  double steady_residual = 0;
  output::Measures measures = output::MeasureTracker().measures();
  std::array<output::CriterionResult, output::kCriteria> criteria{};
  std::array<ChannelPeak, output::kChannels> peaks{};

  const ChannelPeak& peak(output::Channel c) const { return peaks[output::ix(c)]; }
  const output::Measure& measure(output::MeasureId id) const { return measures[static_cast<std::size_t>(id)]; }
};

/// Marks `s` as made now by this library: simcar_version and written_utc (run_scenario calls it
/// when a run ends, before summary.json is written).
void stamp_summary(RunSummary& s);

/// summary.json's text (2-space indented JSON).
std::string summary_json_text(const RunSummary& s);

/// Reads summary.json's text back; throws InputError naming `source` for a malformed or
/// incomplete summary.
RunSummary summary_from_json_text(const std::string& text, const std::string& source);

/// Reads DIR/summary.json (InputError when missing or malformed).
RunSummary read_summary(const std::string& path);

}  // namespace simcar
