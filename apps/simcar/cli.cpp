// The shared pieces of the subcommands (cli.hpp).
#include "cli.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "simcar/core/error.hpp"
#include "simcar/io/files.hpp"
#include "simcar/run/study.hpp"

namespace simcar::cli {

CLI::Option* add_value(CLI::App& app, const std::string& name, std::vector<std::string>& values,
                       const std::string& type, const std::string& help) {
  return app.add_option(name, values, help)->type_name(type)->allow_extra_args(false);
}

CLI::Option* add_value(CLI::App& app, const std::string& name, std::string& value, const std::string& type,
                       const std::string& help) {
  return app.add_option(name, value, help)->type_name(type)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void write_output(const std::string& dir, const std::string& name, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw simcar::OutputError(dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::string file = (std::filesystem::path(dir) / name).string();
  simcar::io::write_file_whole(file, text);
  std::printf("  wrote %s\n", file.c_str());
}

CLI::Option* add_sets(CLI::App& app, std::vector<std::string>& sets) {
  return add_value(app, "--set", sets, "PATH=VALUE", "set a scenario field by its dotted path (repeatable)");
}

CLI::Option* add_scenario(CLI::App& app, std::string& path) {
  return app.add_option("SCENARIO.json", path, "the scenario file (none: the report's sample run)")->type_name("");
}

std::vector<std::pair<const CLI::Option*, std::string>> in_given_order(
    const CLI::App& app, std::initializer_list<const CLI::Option*> options) {
  std::vector<std::pair<const CLI::Option*, std::string>> out;
  std::map<const CLI::Option*, std::size_t> next;
  for (const CLI::Option* o : app.parse_order()) {
    bool wanted = false;
    for (const CLI::Option* w : options) wanted = wanted || w == o;
    if (!wanted) continue;
    const auto& results = o->results();
    std::size_t& k = next[o];
    if (k < results.size()) out.emplace_back(o, results[k++]);
  }
  return out;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double parse_number(const std::string& v, const char* flag) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) throw InputError(flag, "'" + v + "' is not a number");
  return x;
}

int parse_jobs(const std::string& v) {
  const double n = parse_number(v, "--jobs");
  if (n != std::floor(n) || n < 1 || n > 1024) throw InputError("--jobs", "must be a whole number 1-1024");
  return static_cast<int>(n);
}

int parse_precision(const std::string& v) {
  const double n = parse_number(v, "--precision");
  if (n != std::floor(n) || n < 1 || n > 17)
    throw InputError("--precision", "'" + v.substr(0, 40) +
                                        "' is not a whole number 1-17 (significant digits; 17 round-trips a double)");
  return static_cast<int>(n);
}

std::pair<std::string, std::string> parse_set(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw InputError("--set", "'" + kv + "' is not of the form dotted.path=value");
  return {kv.substr(0, eq), simcar::json_value_text(kv.substr(eq + 1))};
}

ProgressLine::ProgressLine()
    : tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()), last_(start_ - std::chrono::seconds(1)) {}

double ProgressLine::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::show(const std::string& text, bool force) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  // pad over the rest of a longer line before
  const std::string pad(width_ > text.size() ? width_ - text.size() : 0, ' ');
  std::fprintf(stderr, "\r%s%s", text.c_str(), pad.c_str());
  std::fflush(stderr);
  width_ = text.size();
  shown_ = true;
}

void ProgressLine::finish() {
  if (tty_ && shown_) std::fprintf(stderr, "\n");
  shown_ = false;
  width_ = 0;
}

void ProgressLine::clear() {
  if (tty_ && shown_) std::fprintf(stderr, "\r%s\r", std::string(width_, ' ').c_str());
  shown_ = false;
  width_ = 0;
}

}  // namespace simcar::cli
