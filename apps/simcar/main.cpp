// simcar: the command-line tool. A thin driver: every number it prints is computed by the
// library. The command line is read with CLI11 (Debian's libcli11-dev): each subcommand has its
// own --help, options take `--out DIR` or `--out=DIR`, and a misspelt option or command gets a
// suggestion. The subcommands are in commands/*.cpp (one file each; the printing ones in
// commands/info.cpp); `simcar --help` lists them.
// Exit codes: 0 done, 1 unexpected error, 2 bad input (usage, scenario), 3 the run failed
// numerically (no result files are left behind), 4 a study or envelope finished with failed runs,
// 5 verdicts differ from the expected file, 6 an output could not be written.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli.hpp"
#include "simcar/simcar.hpp"

namespace {

// edit distance, for the suggestions
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// the closest of `names` to `word` when it is close enough to be a misspelling ("" when none)
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& n : names) {
    const std::size_t d = distance(word, n);
    const bool prefix = word.size() >= 3 && n.compare(0, word.size(), word) == 0;
    if (d < best_d || (prefix && best.empty())) best = n, best_d = std::min(d, best_d);
  }
  return best;
}

std::string command_line_name(const CLI::App& app) { return app.get_parent() ? "simcar " + app.get_name() : "simcar"; }

// an argument the command does not take: an unknown option (with a suggestion) or one positional
// too many; InputError, exit 2
[[noreturn]] void refuse_extra(const CLI::App& app, const std::string& arg) {
  const std::string name = command_line_name(app);
  const std::string see = "see " + name + " --help";
  if (arg.size() > 1 && arg[0] == '-') {
    const std::string given = arg.substr(0, arg.find('='));
    std::vector<std::string> names;
    for (const CLI::Option* o : app.get_options())
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    const std::string guess = closest(given, names);
    throw simcar::InputError(
        given, "unknown option of " + name + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; " + see);
  }
  if (!app.get_parent()) {  // the first word: a command
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const std::string guess = closest(arg, names);
    throw simcar::InputError(
        arg, "unknown command" + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; see simcar --help");
  }
  std::string takes;
  for (const CLI::Option* o : app.get_options())
    if (o->get_positional()) takes += (takes.empty() ? "" : " ") + o->get_name();
  throw simcar::InputError("'" + arg + "'", "unexpected argument: " + name +
                                                (takes.empty() ? " takes no arguments" : " takes " + takes + " only") +
                                                "; " + see);
}

// a usage error CLI11 found (an option without its value, a repeated value where one is allowed)
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* at = &app;  // the subcommand it happened in, for the --help it names
  for (const CLI::App* sub : app.get_subcommands()) at = sub;
  std::string what = e.what();
  // CLI11's "--out: 1 required DIR missing" in the words of the other messages
  const auto needs = what.find(": 1 required "), missing = what.rfind(" missing");
  if (needs != std::string::npos && missing != std::string::npos && missing > needs && missing + 8 == what.size())
    what = what.substr(0, needs) + ": needs a value (" + what.substr(needs + 13, missing - needs - 13) + ")";
  std::fprintf(stderr, "simcar: input error: %s; see %s --help\n", what.c_str(), command_line_name(*at).c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"simcar: the 1983 FRA SIMCAR freight-car model (loaded 100-ton hopper, jointed track).", "simcar"};
  app.set_version_flag("--version", std::string("simcar ") + simcar::version_string(), "print the library version");
  app.require_subcommand(0, 1);
  app.allow_extras();
  std::map<const CLI::App*, simcar::cli::Action> actions;
  const auto add = [&](simcar::cli::Action action) { actions[app.get_subcommands({}).back()] = std::move(action); };
  add(simcar::cli::add_run(app));
  add(simcar::cli::add_study(app));
  add(simcar::cli::add_limit(app));
  add(simcar::cli::add_envelope(app));
  add(simcar::cli::add_curve(app));
  add(simcar::cli::add_modes(app));
  add(simcar::cli::add_track_check(app));
  add(simcar::cli::add_contact_table(app));
  add(simcar::cli::add_verdicts(app));
  for (auto& [sub, action] : simcar::cli::add_printing_commands(app)) actions[sub] = std::move(action);
  for (CLI::App* sub : app.get_subcommands({})) sub->allow_extras();
  app.footer(
      "`simcar COMMAND --help` shows a command's options.\n"
      "Exit codes: 0 done, 1 unexpected error, 2 bad input (usage, scenario), 3 the run failed numerically,\n"
      "4 a study or envelope finished with failed runs, 5 verdicts differ from the expected file, 6 an output\n"
      "could not be written.");

  try {
    if (argc < 2) {  // no command: the list of them, as a usage error
      std::fputs(app.help().c_str(), stderr);
      return 2;
    }
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args[0] == "help") {  // simcar help [COMMAND]: as --help
      args.erase(args.begin());
      bool known = args.empty();
      for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == args[0];
      if (!known) refuse_extra(app, args[0]);
      args.push_back("--help");
    }
    std::reverse(args.begin(), args.end());  // CLI11 reads a reversed vector
    try {
      app.parse(args);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      return usage_error(app, e);
    }
    const auto given = app.get_subcommands();
    // the command's own extras first (an unknown option of `run` is `run`'s)
    if (!given.empty() && !given.front()->remaining().empty())
      refuse_extra(*given.front(), given.front()->remaining().front());
    if (!app.remaining().empty()) refuse_extra(app, app.remaining().front());
    if (given.empty()) {
      std::fputs(app.help().c_str(), stderr);
      return 2;
    }
    return actions.at(given.front())();
  } catch (const simcar::InputError& ex) {
    std::fprintf(stderr, "simcar: input error: %s\n", ex.what());
    return 2;
  } catch (const simcar::OutputError& ex) {
    std::fprintf(stderr, "simcar: output error: %s\n", ex.what());
    return 6;
  } catch (const std::filesystem::filesystem_error& ex) {
    std::fprintf(stderr, "simcar: output error: %s\n", ex.what());
    return 6;
  } catch (const simcar::NumericalError& ex) {
    std::fprintf(stderr, "simcar: the run failed: %s\n", ex.what());
    return 3;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "simcar: error: %s\n", ex.what());
    return 1;
  }
}
