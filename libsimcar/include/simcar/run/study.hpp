#pragma once
/// \file study.hpp
/// Studies: many runs of one car (a list, a grid of any scenario fields crossed, and searches
/// for the critical value of one field), and steady curving tables (§5.3).
///
/// A study file (docs/study.md):
///   { "name": "...", "description": "...",
///     "runs":   [ "scenario.json", {"id": "a", "scenario": "s.json", "set": {"speed_mph": 14}} ],
///     "grids":  [ {"id": "g", "scenario": "s.json", "set": {...},
///                  "vary": {"track.curve_deg": [3, 5, 10], "track.gauge_max_in": [57.5, 58.0]}} ],
///     "limits": [ {"id": "l", "scenario": "s.json", "set": {...}, "vary": "track.gauge_max_in",
///                  "from": 56.5, "to": 59.0, "measure": "wheel_drop_with_rail_deflection",
///                  "tol": 0.05} ] }
/// Scenario paths are relative to the study file; "set" values are any scenario fields by
/// dotted path.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "simcar/run/batch.hpp"

namespace simcar {

/// One run of a study: an id, the scenario file (may be empty: defaults) and the overrides.
struct StudyRun {
  std::string id;
  std::string scenario_path;
  std::vector<std::pair<std::string, std::string>> set;  ///< dotted path, JSON value text
  std::vector<std::string> varied;  ///< a grid's run: the grid's axes (dotted paths), which with_sets may not set
};

/// A search for the value of `vary` at which `measure` first crosses its threshold.
struct LimitSearch {
  std::string id;
  std::string scenario_path;
  std::vector<std::pair<std::string, std::string>> set;
  std::string vary;
  double from = 0, to = 0, tol = 0.01;
  std::string measure;
  /// Run every probe to its end. By default a probe stops at the first sample where its measure
  /// is crossed (RunOptions::stop_when_crossed): the verdicts, hence the limit, are the same,
  /// and a crossed probe's `measure` is its value there, not the whole run's peak.
  bool whole_runs = false;
};

/// A sweep of one field (e.g. speed_mph) run up and then down, each run starting from the state
/// in which the previous one ended, so that both branches of a bistable response appear (the
/// "jump phenomena" of §6.1.1). The scenario's perturbed track must be at least 3 rail lengths;
/// each run after the first starts two rail lengths into it (every axle on perturbed track) and
/// ends at its end (run_out 0), so each run begins at the joints' phase the last one ended at.
struct Sweep {
  std::string id;
  std::string scenario_path;
  std::vector<std::pair<std::string, std::string>> set;
  std::string vary;
  std::vector<double> values;  ///< the up branch, ascending; the down branch runs back
};

struct SweepPoint {
  double value = 0;
  bool up = true;
  bool ok = false;
  bool continued = false;  ///< started from the previous run's end state
  std::string error;
  output::Measures measures{};
  double peak_axle1_left_force_lbf = 0;
};

struct SweepResult {
  Sweep sweep;
  std::vector<SweepPoint> points;  ///< up, then down
};

/// Runs a sweep (its points one after another). A failed point is recorded with its message (it
/// is a result of the sweep, not counted among a study's failed runs); the next starts afresh
/// from steady curving. A sweep that cannot run at all (its scenario does not load, its field is
/// not one, too few perturbed rail lengths) throws, and a study counts it as failed.
SweepResult run_sweep(const Sweep& sweep, const std::string& base_dir = ".");

struct Study {
  std::string name, description;
  /// The study file it was read from ("" when built in code): part of the study's content hash.
  std::string file;
  /// The expected file of stated results (run/expected.hpp), relative to the study file; "" none.
  std::string expected;
  std::vector<StudyRun> runs;  ///< the list, then the grids expanded
  std::vector<LimitSearch> limits;
  std::vector<Sweep> sweeps;
};

/// Reads a study file; throws InputError naming the file, the path and the problem.
Study load_study(const std::string& path);

/// The same study with `set` (dotted path, JSON value text) applied to every run, limit search
/// and sweep after its own assignments, so they win over the file's (`simcar study --set`, e.g.
/// the whole report study under wheel_rail.law = profile). A field an item varies (a grid's
/// axis, a limit search's or sweep's `vary`, a sweep's run_out_ft) cannot be set so: an
/// InputError naming the path and the item. The assignments are checked on the default
/// scenario (InputError naming the path, and integrator_of's check); they enter each item's
/// inputs, hence its `--resume` hash. The description records them.
Study with_sets(Study study, const std::vector<std::pair<std::string, std::string>>& set);

/// The scenario of a study item as `simcar study` runs it: `path` resolved against the study
/// file's folder (empty: the built-in default scenario), then its `set` assignments applied.
/// Throws InputError as load_scenario does.
Scenario study_scenario(const std::string& study_dir, const std::string& path,
                        const std::vector<std::pair<std::string, std::string>>& set);

/// `text` as JSON: itself when it parses, else as a JSON string (a bare word on a command line).
std::string json_value_text(const std::string& text);

/// The measures by name (roll_exceeds_5deg, wheel_lift, rail_climb, wheel_drop_rigid,
/// wheel_drop_with_rail_deflection); throws InputError for another name.
int measure_index(const std::string& name);

struct LimitProbe {
  double value;    ///< the field's value
  double measure;  ///< the measure's value there
  bool crossed;    ///< threshold crossed (or the car derailed)
  /// The run failed (RunFailed) after its measure was crossed: the failure's message. The
  /// probe counts as crossed (the steps before the failure crossed it); "" for a whole run.
  std::string failed_after_crossing;
  /// The probe stopped where its measure was first crossed (LimitSearch::whole_runs false), at
  /// this distance of axle 1, ft; `measure` is the measure's value there.
  std::optional<double> stopped_at_ft;
};
struct LimitResult {
  LimitSearch search;
  std::optional<double> critical_value;  ///< the midpoint of the final bracket; none if no crossing in range
  double bracket_low = 0, bracket_high = 0;
  std::vector<LimitProbe> probes;  ///< every run made, in order
  std::string note;                ///< why there is no critical value, when there is none
};

/// Bracketing and bisection on `vary` between `from` and `to` until the bracket is narrower
/// than `tol`. A derailment counts as crossing. Throws on a failed run. `on_probe`, when given,
/// is called after each run with its probe (a progress line).
LimitResult find_limit(const LimitSearch& search, const std::string& base_dir = ".",
                       const std::function<void(const LimitProbe&)>& on_probe = {});

/// A limit search's result as the JSON of limit.json (critical_value, bracket, every run).
std::string limit_json_text(const LimitResult& r);

/// Runs a study into `out_dir` (results.csv, results.json, `runs/<id>/`, `limits/<id>/limit.json`;
/// the `simcar study` command adds report.html). jobs <= 0: all cores. Returns the number of failed runs, limit
/// searches and sweeps. With `resume`, a run whose `runs/<id>/summary.json` is whole and was made by the same scenario, and a
/// limit search whose limit.json matches, are read back instead of rerun (a run's summary is written last, so its
/// presence means the run finished); the tables come out identical to an uninterrupted study.
int run_study(const Study& study, const std::string& study_dir, const std::string& out_dir, int jobs,
              const Progress& progress = {}, bool resume = false);

/// How `run_study` runs (docs/study.md).
struct StudyOptions {
  int jobs = 0;         ///< threads; <= 0: all cores
  bool resume = false;  ///< reuse every run, limit search and sweep whose inputs' hash matches
  /// Run only part `shard` (1..shards) of `shards` (0: the whole study). A part writes its
  /// runs' own files (`runs/<id>/`, `limits/<id>/`, `sweeps/<id>/`, which no other part writes) and
  /// `DIR/shards/<shard>/manifest.json`, never the tables.
  int shard = 0, shards = 0;
  /// Write the tables from the parts' files, after checking every part is complete and was
  /// made from this study (its content hash); nothing is run.
  bool merge = false;
  /// Significant digits of the runs' timeseries.csv (RunOptions::precision, 1-17). Part of each
  /// run's inputs hash when not the default: a resume at another precision reruns the runs, and
  /// a merge refuses parts written at another one.
  int precision = 6;
  /// Called (serialised) before the first limit search this process runs and after each one:
  /// done, total (a progress line; the runs have `run_study`'s Progress).
  std::function<void(int done, int total)> limit_progress = {};
};

/// What `run_study` did: failures among the runs, limit searches and sweeps of the tables it
/// wrote (or, for a part, of the part), and how many of each kind it read back instead of
/// running. An output that cannot be written (a full disk) is not a failed run: run_study stops
/// starting items and throws OutputError, and a --resume later runs what it did not finish.
struct StudyOutcome {
  int failed = 0;
  /// each failed run, limit search and sweep of this process's items, as "runs/ID: message",
  /// "limits/ID: message" or "sweeps/ID: message" (failed == failures.size())
  std::vector<std::string> failures;
  int runs = 0, runs_reused = 0;
  int limits = 0, limits_reused = 0;
  int sweeps = 0, sweeps_reused = 0;
  int parts = 0;  ///< the parts merged (with StudyOptions::merge)
};

/// Runs a study (or a part of it, or merges its parts) into `out_dir`. A run, limit search or
/// sweep is reused (with `resume`) only when its record's inputs hash (SHA-256 of the simcar
/// version and its fully resolved scenario, with the contents of a track geometry file) is the
/// one it would run with now; everything else is run again. Runs, limit searches and sweeps
/// share one pool of `jobs` threads, the costliest first (study_costs: a limit search or a
/// sweep is a sequence of runs, so it starts before the single runs rather than after them).
/// Holds the output folder's lock (StudyLock) while it works. Throws InputError when the folder
/// is in use, when a part to merge is missing or incomplete, or was made from another study or
/// simcar.
StudyOutcome run_study(const Study& study, const std::string& study_dir, const std::string& out_dir,
                       const StudyOptions& options, const Progress& progress = {});

/// The content hash of a study (hex SHA-256): the simcar version, the study file, every
/// scenario file it names with the vehicle and geometry files those name, and the inputs hash
/// of every run, limit search and sweep. Every part of a sharded study records it; the merge
/// checks it.
std::string study_hash(const Study& study, const std::string& study_dir);

/// Deterministic longest-processing-time assignment of items to `parts` parts: items in order
/// of decreasing cost (ties: lower index first), each to the part with the least cost so far
/// (ties: the lower part). Returns each item's part, 1..parts.
std::vector<int> assign_parts(const std::vector<double>& costs, int parts);

/// The expected cost of each item of a study in simulated seconds, in the order runs, limit
/// searches, sweeps: a run its simulated time, a limit search its expected number of probes
/// (2 + log2(range / tol)) times its first probe's, a sweep its points times its first run's.
std::vector<double> study_costs(const Study& study, const std::string& study_dir);

/// The part (1..shards) of every item (runs, limit searches, sweeps) of a study.
std::vector<int> study_parts(const Study& study, const std::string& study_dir, int shards);

/// Hex SHA-256 of `bytes` (FIPS 180-4).
std::string sha256_hex(const std::string& bytes);

/// The bytes of every file a run of `s` reads besides the scenario itself (its track geometry
/// file, its wheel and rail profile files), each under its path, for the inputs hashes that
/// decide what a --resume reuses: an edited profile or geometry file is run again.
std::string scenario_file_bytes(const Scenario& s);

/// The lock of an output folder: DIR/.simcar.lock for a whole study or a merge, or
/// DIR/shards/K/.simcar.lock for part K, each naming its holder (pid and host). Refuses
/// (InputError) when another live process holds it, or holds the whole-study lock while a part
/// starts (or a part's while a whole study or a merge starts); a lock left by a process of this
/// host that is no longer running is taken over, with a message on stderr. A lock the same
/// thread holds already is shared (a nested StudyLock does nothing); one another thread of this
/// process holds is refused (InputError). Released when destroyed.
class StudyLock {
 public:
  StudyLock(const std::string& out_dir, int shard = 0);
  ~StudyLock();
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

 private:
  std::string path_, key_;
  bool owned_ = false;
};

/// Steady curving (§5.3) of a scenario's car on its curve, solved as an equilibrium.
struct AxleSteady {
  double force_left, force_right;  ///< lateral force on each rail, lb (+ toward the left)
  double load_left, load_right;    ///< vertical, lb
  double angle_of_attack_deg;      ///< psi_i relative to the track
  double lateral_in;               ///< y_i relative to the track centreline
  double yaw_moment;               ///< lb in
};
std::array<AxleSteady, 4> steady_curving(const Scenario& s);

}  // namespace simcar
