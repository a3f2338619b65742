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
#include "simcar/output/channels.hpp"
#include "simcar/output/measures.hpp"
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
  s.imbue(std::locale::classic());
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
    const fs::path file = dir_ / "results.json";
    const json results = read_json(file);
    // the tables as run_study writes them: every run with its id and status, every limit search
    // with its id and critical value
    try {
      for (const json& r : results.at("runs")) {
        (void)r.at("status").get<std::string>();
        runs_[r.at("id").get<std::string>()] = r;
      }
      for (const json& l : results.at("limits")) {
        (void)l.at("critical_value");
        limits_[l.at("id").get<std::string>()] = l;
      }
    } catch (const json::exception& e) {
      throw InputError(file.string(), std::string("is not a study's results.json: ") + e.what());
    }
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
    if (agg != "min" && agg != "max") bad(where, "\"aggregate\" of limits is \"min\" or \"max\", not '" + agg + "'");
    Value v;
    for (const auto& id : q.at("limits")) {
      const auto c = st.limit(id.get<std::string>());
      if (!c) {
        // a search with no limit in its range has none to take; one missing or failed leaves
        // the aggregate unknown: n/a
        const std::string why = st.limit_absence(id.get<std::string>());
        if (why.rfind("no limit in the searched range", 0) == 0) continue;
        Value none;
        none.text = why + ": limit " + id.get<std::string>() + ", one of the " + std::to_string(q.at("limits").size());
        return none;
      }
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
    if (!one.present) {  // an aggregate without one of its runs is not the aggregate: n/a
      Value none;
      none.text = one.text + ": run " + id + ", one of the " + std::to_string(q.at("runs").size()) + " runs";
      return none;
    }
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

// The form of one row (expected.hpp), checked without a study: every key a row may have, the
// names of channels and measures, the aggregates, the compare kinds and their numbers.
void check_row(const json& r, const std::string& where) {
  if (!r.is_object()) bad(where, "expected an object");
  for (auto it = r.begin(); it != r.end(); ++it)
    if (!(it.key() == "section" || it.key() == "statement" || it.key() == "report" || it.key() == "quantity" ||
          it.key() == "compare" || it.key() == "verdict" || it.key() == "reading" || it.key() == "before"))
      bad(where + "." + it.key(), "unknown key");
  const auto string_at = [&](const json& j, const char* key, const std::string& at) {
    if (!j.contains(key) || !j.at(key).is_string()) bad(at + "." + key, "expected a string");
    return j.at(key).get<std::string>();
  };
  const auto number_at = [&](const json& j, const char* key, const std::string& at) {
    if (!j.contains(key) || !j.at(key).is_number()) bad(at + "." + key, "expected a number");
    return j.at(key).get<double>();
  };
  for (const char* k : {"section", "statement", "report"}) string_at(r, k, where);
  const std::string verdict = string_at(r, "verdict", where);
  if (verdict != "agrees" && verdict != "differs" && verdict != "calibrated" && verdict != "n/a")
    bad(where + ".verdict", "'" + verdict + "' is not agrees, differs, calibrated or n/a");
  if (r.contains("reading")) string_at(r, "reading", where);
  if (r.contains("before")) {
    const json& b = r.at("before");
    if (!b.is_object()) bad(where + ".before", "expected an object {\"simcar\": value, \"verdict\": ...}");
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!it->is_string() || (it.key() != "simcar" && it.key() != "verdict"))
        bad(where + ".before." + it.key(), "expected \"simcar\" or \"verdict\", each a string");
  }

  if (!r.contains("quantity") || !r.at("quantity").is_object()) bad(where + ".quantity", "expected an object");
  const json& q = r.at("quantity");
  const std::string qw = where + ".quantity";
  const int forms = static_cast<int>(q.contains("run")) + static_cast<int>(q.contains("runs")) +
                    static_cast<int>(q.contains("limit")) + static_cast<int>(q.contains("limits"));
  if (forms != 1) bad(qw, "needs exactly one of run, runs, limit or limits");
  const auto ids = [&](const char* key) {
    if (!q.at(key).is_array() || q.at(key).empty()) bad(qw + "." + key, "expected a non-empty array of ids");
    for (const auto& id : q.at(key))
      if (!id.is_string()) bad(qw + "." + key, "expected a non-empty array of ids");
  };
  const std::string agg = q.contains("aggregate") ? string_at(q, "aggregate", qw) : "";
  bool crossed = false;  // the quantity is a truth (a measure's "crossed"), not a number
  if (q.contains("limit") || q.contains("limits")) {
    if (q.contains("limit")) {
      string_at(q, "limit", qw);
      if (!agg.empty()) bad(qw + ".aggregate", "one limit takes no aggregate");
    } else {
      ids("limits");
      if (agg != "min" && agg != "max") bad(qw + ".aggregate", "of limits is \"min\" or \"max\", not '" + agg + "'");
    }
  } else {
    if (q.contains("run")) {
      string_at(q, "run", qw);
      if (!agg.empty()) bad(qw + ".aggregate", "one run takes no aggregate");
    } else {
      ids("runs");
    }
    if (q.contains("peak") == q.contains("measure")) bad(qw, "a run quantity needs \"peak\" or \"measure\"");
    if (q.contains("peak")) {
      output::channel_from_name(string_at(q, "peak", qw), qw + ".peak");
      const std::string of = q.contains("of") ? string_at(q, "of", qw) : "max";
      if (of != "max" && of != "min") bad(qw + ".of", "is \"max\" or \"min\", not '" + of + "'");
    } else {
      try {
        output::measure_from_name(string_at(q, "measure", qw));
      } catch (const InputError& e) {
        bad(qw + ".measure", e.what());
      }
      const std::string field = q.contains("field") ? string_at(q, "field", qw) : "value";
      if (field != "value" && field != "crossed")
        bad(qw + ".field", "is \"value\" or \"crossed\", not '" + field + "'");
      crossed = field == "crossed";
    }
    if (q.contains("runs")) {
      if (agg == "all" || agg == "any") {
        if (!crossed) bad(qw + ".aggregate", "'" + agg + "' needs a measure's \"field\": \"crossed\"");
      } else if (agg == "max" || agg == "min" || agg == "argmax") {
        if (crossed) bad(qw + ".aggregate", "'" + agg + "' needs a number, not a measure's \"crossed\"");
        if (agg == "argmax") {
          if (!q.contains("measure")) bad(qw + ".aggregate", "'argmax' needs a measure");
          // a top-level number of the scenario (speed_mph)
          static const json scenario = json::parse(to_json_string(Scenario{}));
          const std::string by = string_at(q, "by", qw);
          if (!scenario.contains(by) || !scenario.at(by).is_number())
            bad(qw + ".by", "'" + by + "' is not a number of the scenario's top level (e.g. speed_mph)");
        }
      } else {
        bad(qw + ".aggregate", "of runs is max, min, all, any or argmax, not '" + agg + "'");
      }
      if (agg == "argmax") crossed = false;  // the quantity is the "by" field's value
    }
  }

  if (!r.contains("compare") || !r.at("compare").is_object()) bad(where + ".compare", "expected an object");
  const json& c = r.at("compare");
  const std::string cw = where + ".compare";
  const std::string kind = string_at(c, "kind", cw);
  if (kind == "calibrated") return;
  if (kind == "equals") {
    if (!c.contains("value") || !c.at("value").is_boolean()) bad(cw + ".value", "expected true or false");
    if (!crossed) bad(cw + ".kind", "'equals' needs a crossed quantity (a measure's \"field\": \"crossed\")");
    return;
  }
  if (crossed) bad(cw + ".kind", "'" + kind + "' needs a number, not a measure's \"crossed\" (use 'equals')");
  if (kind == "near" || kind == "relative") {
    const double value = number_at(c, "value", cw);
    if (!(number_at(c, "tolerance", cw) >= 0.0)) bad(cw + ".tolerance", "expected a number >= 0");
    if (kind == "relative" && value == 0.0) bad(cw + ".value", "0: a relative comparison needs a value other than 0");
  } else if (kind == "below") {
    number_at(c, "value", cw);
  } else if (kind == "within") {
    if (!(number_at(c, "low", cw) < number_at(c, "high", cw))) bad(cw, "'within' needs low < high");
  } else if (kind == "band") {
    number_at(c, "value", cw);
    if (!(number_at(c, "below", cw) >= 0.0)) bad(cw + ".below", "expected a number >= 0");
    if (!(number_at(c, "step", cw) > 0.0)) bad(cw + ".step", "expected a number > 0");
  } else {
    bad(cw + ".kind", "'" + kind + "' is not near, relative, equals, below, within, band or calibrated");
  }
}

// the expected file's rows, each checked (check_row)
json checked_rows(const std::string& expected_path) {
  const json doc = read_json(expected_path);
  if (!doc.is_object() || !doc.contains("rows") || !doc.at("rows").is_array())
    bad(expected_path, "is not an expected file: it needs \"rows\", an array of stated results");
  const json& rows = doc.at("rows");
  for (std::size_t i = 0; i < rows.size(); ++i)
    check_row(rows[i], expected_path + ": rows[" + std::to_string(i) + "]");
  return rows;
}

}  // namespace

void check_expected_file(const std::string& expected_path) { (void)checked_rows(expected_path); }

std::vector<StatedResult> compare_stated_results(const std::string& out_dir, const std::string& expected_path) {
  const json rows = checked_rows(expected_path);
  Study st(out_dir);
  std::vector<StatedResult> out;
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
