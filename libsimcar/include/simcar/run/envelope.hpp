#pragma once
/// \file envelope.hpp
/// The safe envelope of a car (docs/envelope.md): for each curvature, the largest value of
/// each track variable at which no selected criterion trips at any speed of a range (the
/// report's §6.1 tables, generalised), set beside what the FRA Track Safety Standards (49 CFR
/// 213, track/part213.hpp) allow of that variable in classes 1-5, with a verdict per class.
///
/// The limit of one (curvature, variable, speed) is a bisection of the variable between its
/// range's ends (the algorithm of find_limit in study.hpp: both ends probed, then halved until
/// the bracket is narrower than the tolerance, at most 200 probes); a probe "trips" when any
/// selected criterion (output/criteria.hpp) or measure (output/measures.hpp) trips, or the car
/// derails; a run that fails numerically counts as a trip ("run_failed": the limit is then at
/// most where the model stops being valid). A cell's limit is the least over the speeds. The class allowance is the
/// largest value of the variable, alone on the scenario's track at that curvature, that the part213.hpp check of the
/// class passes (bisection to 0.0001 in).

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "simcar/scenario/scenario.hpp"

namespace simcar {

/// A track variable of the envelope.
struct EnvelopeVariable {
  std::string name;   ///< gauge, crosslevel, alignment, sinusoid, sinusoid:W (W: wavelength, ft)
  std::string field;  ///< the scenario field it stands for (for tables; alignment: track.segments)
  std::string description;
  double from = 0, to = 0;  ///< the search range, in
  double tol = 0.05;        ///< the bisection's tolerance, in
  /// the class allowances are searched from `from` up to this (the scenario field's largest
  /// allowed value: the check is cheap, and a class may allow more than the car's range)
  double allowance_to = 0;
  double wavelength_ft = 0;  ///< sinusoid: the wavelength (0: the scenario's)
};

/// The variable of that name for a scenario (its range starts at the scenario's minimum gauge
/// for `gauge`, at 0 otherwise); InputError (field `--vars`) naming the allowed names.
EnvelopeVariable envelope_variable(const std::string& name, const Scenario& base);

/// The scenario overrides (dotted path, JSON text) that set `v` to `value` on `base`, keeping
/// the scenario's other perturbations (`isolated`: with every other perturbation of the
/// track removed, as the class allowance is computed).
std::vector<std::pair<std::string, std::string>> envelope_sets(const EnvelopeVariable& v, double value,
                                                               const Scenario& base, bool isolated = false);

/// The criteria and measures a probe may be judged by: criteria_table() names, then
/// measure_table() names.
std::vector<std::string> envelope_criterion_names();
/// The default selection (docs/envelope.md).
std::vector<std::string> default_envelope_criteria();

/// The highest freight speed of a class, mph (49 CFR 213.9(a): 10, 25, 40, 60, 80).
double class_max_freight_speed_mph(int fra_class);

struct EnvelopeSpec {
  std::string scenario_path;                             ///< "" : the default (sample) scenario
  std::vector<std::pair<std::string, std::string>> set;  ///< --set overrides, JSON text values
  std::vector<double> speeds_mph;                        ///< 1-80 mph
  std::vector<double> curves_deg;                        ///< 0-30 deg
  std::vector<std::string> variables;                    ///< envelope_variable() names
  std::vector<std::string> criteria;                     ///< envelope_criterion_names()
  double tol = 0;                                        ///< > 0: every variable's tolerance, in
};

/// Parses "A:B:STEP" (or "A:B", step 1, or one number) as speeds in mph, each within 1-80;
/// InputError naming `option`, the text and what is allowed.
std::vector<double> parse_speed_range(const std::string& text, const std::string& option = "--speeds");
/// Parses a comma-separated list of numbers within [lo, hi] (unit for the message).
std::vector<double> parse_number_list(const std::string& text, const std::string& option, double lo, double hi,
                                      const std::string& unit);
/// Splits a comma-separated list of names (empty items are an InputError naming `option`).
std::vector<std::string> parse_name_list(const std::string& text, const std::string& option);

/// Checks a spec (speeds, curves, names, tolerance; the scenario and every --set load); throws
/// InputError naming the option, the value and what is allowed.
void validate_envelope_spec(const EnvelopeSpec& spec);

/// What a probe run found: the names of the selected criteria that tripped ("derailed" when
/// the car derailed); empty: none tripped.
using EnvelopeProbeFn = std::function<std::vector<std::string>(const Scenario&, const std::vector<std::string>&)>;
/// The real probe: run_scenario, judged by the summary's criteria and measures.
std::vector<std::string> run_envelope_probe(const Scenario& s, const std::vector<std::string>& criteria);

struct EnvelopeProbe {
  double value = 0;
  bool tripped = false;
  /// what tripped; "run_failed" when the run failed numerically (NumericalError: the car left
  /// the model's small-motion range, or a step did not converge), counted as a trip
  std::vector<std::string> tripped_by;
  std::string note;  ///< the failed run's message
};

/// One limit search: a curvature, a variable, a speed.
struct EnvelopeSearch {
  double curve_deg = 0, speed_mph = 0;
  std::string variable;
  /// "bracketed": safe below, trips above; "safe_over_range": nothing trips up to `to`;
  /// "trips_at_start": it trips already at `from`; "failed": a run failed (error)
  std::string status;
  double safe = 0;                      ///< the largest value seen not to trip (status bracketed, safe_over_range)
  std::optional<double> trips;          ///< the least value seen to trip
  std::vector<std::string> tripped_by;  ///< what tripped at `trips`
  std::vector<EnvelopeProbe> probes;
  std::string error;
  bool resumed = false;  ///< read back from an earlier run's file (--resume)
};

/// A class's verdict for one cell.
struct ClassVerdict {
  int fra_class = 0;
  double max_speed_mph = 0;             ///< 49 CFR 213.9(a)
  std::optional<double> allowance;      ///< the largest value the class allows; none: not even the bare track
  bool allowance_at_range_end = false;  ///< the class allowed all searched (allowance = allowance_to)
  std::string governing_rule;           ///< the rule the allowance stops at ("" when at the range end)
  /// "keeps": the car was run at the allowance (or beyond) at every speed the class allows
  /// without a trip; "does_not_keep": it tripped at or below the allowance at such a speed;
  /// "undecided": the allowance lies inside the final bracket (closer than the tolerance);
  /// "no_speed": no speed of the range is allowed on the class; "not_applicable": the class
  /// does not allow the bare track (allowance none) or a search failed
  std::string verdict;
  std::optional<double> margin;  ///< limit - allowance, in (+: spare; -: the class allows this much beyond)
  bool margin_at_least = false;  ///< the limit lay beyond the range: the margin is a lower bound
};

/// The verdict rule (docs/envelope.md) for a limit bracket [safe, trips] (trips: none when
/// nothing tripped up to the range's end; safe: none when it tripped at the start) against
/// an allowance. The limit is the bracket's midpoint, or `safe` when nothing tripped.
/// `allowance_lower_bound`: the class allowed everything searched, so it allows at least the
/// allowance; a car safe up to it is then undecided.
ClassVerdict class_verdict(std::optional<double> safe, std::optional<double> trips, std::optional<double> allowance,
                           bool allowance_lower_bound = false);

struct EnvelopeCell {
  double curve_deg = 0;
  EnvelopeVariable variable;
  std::vector<EnvelopeSearch> searches;  ///< one per speed, in the spec's order
  /// the least over all speeds: the largest value safe at every speed, and the least that tripped
  std::optional<double> safe;
  std::optional<double> trips;
  std::optional<double> limit;            ///< the midpoint of [safe, trips], or safe when nothing tripped
  std::optional<double> governing_speed;  ///< the speed of `trips`
  std::vector<std::string> tripped_by;    ///< what tripped there
  std::array<ClassVerdict, 5> classes{};
  std::string error;  ///< a failed search's message
};

struct EnvelopeResult {
  EnvelopeSpec spec;
  std::string scenario_json;        ///< the base scenario as loaded (with --set)
  std::vector<EnvelopeCell> cells;  ///< variable-major, then curvature
  int failed = 0;                   ///< failed searches
  int runs = 0, resumed = 0;        ///< probe runs made now; searches read back
};

/// The allowance of a class for a variable on `base` at its curvature: bisection on the
/// part213.hpp check (every rule it checks) of the track with the variable alone.
ClassVerdict class_allowance(const EnvelopeVariable& v, const Scenario& base, int fra_class);

/// Progress after each search: done, total.
using EnvelopeProgress = std::function<void(int done, int total)>;

struct EnvelopeOptions {
  int jobs = 0;  ///< <= 0: one per hardware thread
  /// where the searches' files go (DIR/searches/*.json, written as each search ends); "" none
  std::string out_dir;
  bool resume = false;    ///< read back a search whose file's inputs match
  EnvelopeProbeFn probe;  ///< empty: run_envelope_probe
  EnvelopeProgress progress;
};

/// Runs the envelope. Failed searches are recorded in their cells (result.failed), not thrown.
EnvelopeResult run_envelope(const EnvelopeSpec& spec, const EnvelopeOptions& options = {});

/// envelope.json's text, and the table (envelope.csv: a row per variable and curvature).
std::string envelope_json_text(const EnvelopeResult& r);
std::string envelope_csv_text(const EnvelopeResult& r);
/// A plain table for a terminal: a line per variable and curvature, the classes' verdicts.
std::string envelope_table_text(const EnvelopeResult& r);

/// Writes DIR/envelope.json, DIR/envelope.csv and any `extra` files (name, content; e.g. the
/// page) whole: every file is written and synced under a temporary name before any is renamed.
void write_envelope(const EnvelopeResult& r, const std::string& out_dir,
                    const std::vector<std::pair<std::string, std::string>>& extra = {});

}  // namespace simcar
