#pragma once
// The pieces the `simcar` subcommands share (apps/simcar/commands/*.cpp): how a subcommand is
// registered on the CLI11 app, the number and list readers whose messages name the option, and
// the progress line on a terminal.

#include <chrono>
#include <functional>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace simcar::cli {

/// What a subcommand does once the whole command line has parsed: its exit code. It throws
/// InputError, NumericalError, OutputError as the library does (main.cpp maps them to exit codes).
using Action = std::function<int()>;

/// Each adds its subcommand (with its options and its --help) to `app` and returns its action.
Action add_run(CLI::App& app);
Action add_study(CLI::App& app);
Action add_limit(CLI::App& app);
Action add_curve(CLI::App& app);
Action add_envelope(CLI::App& app);
Action add_modes(CLI::App& app);
Action add_track_check(CLI::App& app);
Action add_contact_table(CLI::App& app);
Action add_verdicts(CLI::App& app);
/// defaults, schema, channels, parameters, check, version: the commands that print
std::vector<std::pair<CLI::App*, Action>> add_printing_commands(CLI::App& app);

/// A value option: one value per occurrence (a repeated option keeps every value, in order).
CLI::Option* add_value(CLI::App& app, const std::string& name, std::vector<std::string>& values,
                       const std::string& type, const std::string& help);
/// A single-valued option (a repeated one: the last value counts, as before CLI11).
CLI::Option* add_value(CLI::App& app, const std::string& name, std::string& value, const std::string& type,
                       const std::string& help);
/// The optional SCENARIO.json positional (empty: the report's sample scenario).
CLI::Option* add_scenario(CLI::App& app, std::string& path);
/// DIR/NAME written whole (DIR made if missing), then "  wrote DIR/NAME" on stdout; an
/// OutputError naming DIR when it cannot be made.
void write_output(const std::string& dir, const std::string& name, const std::string& text);

/// --set PATH=VALUE (repeatable), as every command that takes a scenario has it.
CLI::Option* add_sets(CLI::App& app, std::vector<std::string>& sets);

/// The values of `options` in the order they were given on the command line (--set beside
/// --integrator and --dt: a later one wins), each with its option.
std::vector<std::pair<const CLI::Option*, std::string>> in_given_order(
    const CLI::App& app, std::initializer_list<const CLI::Option*> options);

/// a number as text that reads back to the same double (never std::to_string's 6 decimals)
std::string number_text(double v);
/// `v` as a finite number; InputError naming `flag` otherwise.
double parse_number(const std::string& v, const char* flag);
/// --jobs N: a whole number 1-1024.
int parse_jobs(const std::string& v);
/// --precision N: a whole number 1-17 (significant digits of timeseries.csv).
int parse_precision(const std::string& v);
/// --set dotted.path=value as (path, JSON text of the value); InputError naming --set otherwise.
std::pair<std::string, std::string> parse_set(const std::string& kv);

/// A progress line on stderr ("\r..."), only when stderr is a terminal (tests and CI see none);
/// at most 5 updates a second unless forced.
class ProgressLine {
 public:
  ProgressLine();
  bool active() const { return tty_; }
  void show(const std::string& text, bool force = false);
  /// Ends the line (a newline), if one was shown.
  void finish();
  /// Blanks the line, if one was shown (what follows on stdout says the same, whole).
  void clear();
  /// Seconds since the line was made.
  double elapsed() const;

 private:
  bool tty_;
  bool shown_ = false;
  std::size_t width_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace simcar::cli
