// The report's stated results as data: see simcar/run/expected.hpp.
#include "simcar/run/expected.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/run/summary.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError(p.string(), "cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(p.string(), std::string("malformed JSON: ") + e.what());
  }
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// a quantity's value: a number, a truth, or nothing (not in the study, failed, or a limit
// search that found no limit in its range), with the reason in `text`
struct Value {
  bool present = false, is_bool = false, truth = false;
  double number = 0;
  std::string text = "not in this study";  // how it reads on the page
};

class Study {
 public:
  explicit Study(const std::string& dir) : dir_(dir) {
    const json results = read_json(dir_ / "results.json");
    for (const json& r : results.at("runs")) runs_[r.at("id").get<std::string>()] = r;
    for (const json& l : results.at("limits")) limits_[l.at("id").get<std::string>()] = l;
  }
  // why run `id` has no summary
  std::string run_absence(const std::string& id) const {
    const auto r = runs_.find(id);
    return r == runs_.end() ? "not in this study" : "run failed";
  }
  // why limit `id` has no critical value: missing, failed, or none in the searched range
  std::string limit_absence(const std::string& id) const {
    const auto l = limits_.find(id);
    if (l == limits_.end()) return "not in this study";
    if (l->second.contains("error")) return "limit search failed";
    const std::string note = l->second.value("note", "");
    return "no limit in the searched range" + (note.empty() ? std::string() : " (" + note + ")");
  }
  // a run's summary, or null when the run is missing or failed
  const RunSummary* summary(const std::string& id) {
    const auto r = runs_.find(id);
    if (r == runs_.end() || r->second.at("status") == "failed") return nullptr;
    auto [it, fresh] = summaries_.try_emplace(id);
    if (fresh) {
      std::error_code ec;
      const fs::path p = dir_ / "runs" / id / "summary.json";
      if (fs::exists(p, ec)) it->second = read_summary(p.string());
    }
    return it->second ? &*it->second : nullptr;
  }
  std::optional<double> limit(const std::string& id) const {
    const auto l = limits_.find(id);
    if (l == limits_.end() || l->second.at("critical_value").is_null()) return std::nullopt;
    return l->second.at("critical_value").get<double>();
  }

 private:
  fs::path dir_;
  std::map<std::string, json> runs_, limits_;
  std::map<std::string, std::optional<RunSummary>> summaries_;
};

[[noreturn]] void bad(const std::string& where, const std::string& what) { throw InputError(where, what); }

// one run's quantity: a peak or a measure
Value run_value(Study& st, const std::string& id, const json& q, const std::string& where) {
  Value v;
  const RunSummary* s = st.summary(id);
  if (s == nullptr) {
    v.text = st.run_absence(id);
    return v;
  }
  v.present = true;
  if (q.contains("peak")) {
    const std::string of = q.value("of", "max");
    if (of != "max" && of != "min") bad(where, "\"of\" is \"max\" or \"min\", not '" + of + "'");
    const ChannelPeak& p = s->peak(output::channel_from_name(q.at("peak").get<std::string>(), where));
    v.number = of == "max" ? p.max : p.min;
    v.text = fmt(v.number, 5);
  } else if (q.contains("measure")) {
    const output::Measure& m = s->measure(output::measure_from_name(q.at("measure").get<std::string>()));
    if (q.value("field", "value") == "crossed") {
      v.is_bool = true;
      v.truth = m.crossed;
      v.text = v.truth ? "crossed" : "not crossed";
    } else {
      v.number = m.peak;
      v.text = fmt(v.number, 4) + " " + m.unit;
    }
  } else {
    bad(where, "a run quantity needs \"peak\" or \"measure\"");
  }
  return v;
}

Value quantity(Study& st, const json& q, const std::string& where) {
  if (q.contains("run")) return run_value(st, q.at("run").get<std::string>(), q, where);
  if (q.contains("limit")) {
    Value v;
    const std::string id = q.at("limit").get<std::string>();
    if (const auto c = st.limit(id)) {
      v.present = true;
      v.number = *c;
      v.text = fmt(*c, 4);
    } else {
      v.text = st.limit_absence(id);
    }
    return v;
  }
  const std::string agg = q.value("aggregate", "");
  if (q.contains("limits")) {
    Value v;
    for (const auto& id : q.at("limits")) {
      const auto c = st.limit(id.get<std::string>());
      if (!c) continue;
      if (!v.present || (agg == "min" ? *c < v.number : *c > v.number)) v.number = *c;
      v.present = true;
    }
    if (v.present) v.text = fmt(v.number, 4) + " (" + agg + " of " + std::to_string(q.at("limits").size()) + ")";
    else if (!q.at("limits").empty()) v.text = st.limit_absence(q.at("limits")[0].get<std::string>());
    return v;
  }
  if (!q.contains("runs")) bad(where, "a quantity needs run, runs, limit or limits");
  Value v;
  std::string best_id;
  double best_by = 0;
  int n = 0;
  for (const auto& idj : q.at("runs")) {
    const std::string id = idj.get<std::string>();
    const Value one = run_value(st, id, q, where);
    if (!one.present) continue;
    ++n;
    if (agg == "all" || agg == "any") {
      v.is_bool = true;
      const bool first = !v.present;
      v.truth = first ? one.truth : (agg == "all" ? v.truth && one.truth : v.truth || one.truth);
    } else if (agg == "max" || agg == "min" || agg == "argmax") {
      const bool better = !v.present || (agg == "min" ? one.number < v.number : one.number > v.number);
      if (better) {
        v.number = one.number;
        best_id = id;
        if (agg == "argmax")  // a top-level scenario field, e.g. speed_mph
          best_by = json::parse(to_json_string(st.summary(id)->scenario)).at(q.at("by").get<std::string>()).get<double>();
      }
    } else {
      bad(where, "unknown aggregate '" + agg + "'");
    }
    v.present = true;
  }
  if (!v.present) {
    if (!q.at("runs").empty()) v.text = st.run_absence(q.at("runs")[0].get<std::string>());
    return v;
  }
  if (agg == "argmax") {
    const double at = v.number;
    v.number = best_by;
    v.text = fmt(best_by, 3) + " (" + q.at("measure").get<std::string>() + " " + fmt(at, 3) + ", run " + best_id + ")";
  } else if (v.is_bool) {
    v.text = std::string(v.truth ? (agg == "all" ? "all crossed" : "crossed in some") :
                                   (agg == "all" ? "not all crossed" : "crossed in none")) +
             " (" + std::to_string(n) + " runs)";
  } else {
    v.text = fmt(v.number, 5) + " (" + agg + " of " + std::to_string(n) + " runs, " + best_id + ")";
  }
  return v;
}

std::string judge(const Value& v, const json& c, std::string& note, const std::string& where) {
  const std::string kind = c.at("kind").get<std::string>();
  if (kind == "calibrated") return "calibrated";
  if (kind == "equals") {
    if (!v.is_bool) bad(where, "compare 'equals' needs a crossed quantity");
    return v.truth == c.at("value").get<bool>() ? "agrees" : "differs";
  }
  if (v.is_bool) bad(where, "compare '" + kind + "' needs a number");
  const double q = v.number;
  if (kind == "near") return std::fabs(q - c.at("value").get<double>()) <= c.at("tolerance").get<double>() ? "agrees" : "differs";
  if (kind == "relative") {
    const double r = q / c.at("value").get<double>() - 1.0;
    note = (note.empty() ? "" : note + "; ") + (r >= 0 ? "+" : "") + fmt(100.0 * r, 2) + " %";
    return std::fabs(r) <= c.at("tolerance").get<double>() ? "agrees" : "differs";
  }
  if (kind == "below") return q < c.at("value").get<double>() ? "agrees" : "differs";
  if (kind == "within") return q > c.at("low").get<double>() && q < c.at("high").get<double>() ? "agrees" : "differs";
  if (kind == "band") {
    const double value = c.at("value").get<double>();
    return q >= value - c.at("below").get<double>() && q < value + c.at("step").get<double>() ? "agrees" : "differs";
  }
  bad(where, "unknown compare kind '" + kind + "'");
}

}  // namespace

std::vector<StatedResult> compare_stated_results(const std::string& out_dir, const std::string& expected_path) {
  const json doc = read_json(expected_path);
  Study st(out_dir);
  std::vector<StatedResult> out;
  const json& rows = doc.at("rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json& r = rows[i];
    const std::string where = expected_path + ": rows[" + std::to_string(i) + "]";
    try {
      StatedResult s;
      s.section = r.at("section").get<std::string>();
      s.statement = r.at("statement").get<std::string>();
      s.report = r.at("report").get<std::string>();
      s.expected_verdict = r.at("verdict").get<std::string>();
      s.note = r.value("reading", "");
      if (r.contains("before")) {
        s.before = r.at("before").value("simcar", "");
        s.before_verdict = r.at("before").value("verdict", "");
      }
      const Value v = quantity(st, r.at("quantity"), where);
      if (!v.present) {
        s.ours = v.text;
        s.verdict = "n/a";
      } else {
        s.ours = v.text;
        s.verdict = judge(v, r.at("compare"), s.note, where);
      }
      out.push_back(s);
    } catch (const json::exception& e) {
      throw InputError(where, std::string("malformed row: ") + e.what());
    }
  }
  return out;
}

}  // namespace simcar
