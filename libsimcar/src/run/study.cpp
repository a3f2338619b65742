// Studies, limit searches and steady curving tables: see simcar/run/study.hpp.
#include "simcar/run/study.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "simcar/core/error.hpp"
#include "simcar/integrate/steady.hpp"
#include "simcar/io/files.hpp"
#include "simcar/io/json.hpp"
#include "simcar/core/units.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& source, const std::string& path, const std::string& msg) {
  throw InputError(path, msg + " (in " + source + ")");
}

void only_keys(const json& j, std::initializer_list<const char*> keys, const std::string& source,
               const std::string& path) {
  if (!j.is_object()) bad(source, path, "expected an object, got " + io::brief(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) bad(source, path + "." + it.key(), "unknown key");
  }
}

std::string text(const json& j, const char* key, const std::string& source, const std::string& path,
                 const std::string& fallback = "") {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string()) bad(source, path + "." + key, "expected a string, got " + io::brief(j.at(key)));
  return j.at(key).get<std::string>();
}

std::vector<std::pair<std::string, std::string>> sets(const json& j, const std::string& source,
                                                      const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!j.contains("set")) return out;
  const json& s = j.at("set");
  if (!s.is_object()) bad(source, path + ".set", "expected an object of dotted.path: value");
  for (auto it = s.begin(); it != s.end(); ++it) out.emplace_back(it.key(), it->dump());
  return out;
}

// a run's folder name: letters, digits, '-', '_' and '.', never empty and not starting with '.'
// (so ".." or "" cannot write outside runs/)
std::string safe_id(std::string id) {
  for (char& c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '-';
  if (id.empty() || id.front() == '.')
    throw InputError("id", "'" + id.substr(0, 60) +
                               "' is not a usable id: ids name folders, so they may not be empty or start with '.'");
  return id;
}

std::string format_value(const std::string& json_text) {
  const json v = json::parse(json_text);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

Scenario scenario_of(const std::string& dir, const std::string& path,
                     const std::vector<std::pair<std::string, std::string>>& set) {
  std::vector<std::string> assignments;
  for (const auto& [k, v] : set) assignments.push_back(k + "=" + v);
  const std::string resolved = path.empty() ? "" : (fs::path(dir) / path).string();
  return load_scenario(resolved, assignments);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string json_value_text(const std::string& text) {
  try {
    return json::parse(text).dump();
  } catch (const json::exception&) {
    return json(text).dump();
  }
}

int measure_index(const std::string& name) { return static_cast<int>(output::measure_from_name(name)); }

Study load_study(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a study file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the study file");
  std::stringstream buf;
  buf << in.rdbuf();
  const json j = io::parse_json_strict(buf.str(), path);
  only_keys(j, {"name", "description", "expected", "set", "runs", "grids", "limits", "sweeps"}, path, "study");
  // "set" at the top applies to every run and limit search, before their own "set"
  const auto common = sets(j, path, "study");
  const auto with_common = [&](std::vector<std::pair<std::string, std::string>> own) {
    own.insert(own.begin(), common.begin(), common.end());
    return own;
  };
  Study st;
  st.name = text(j, "name", path, "study", fs::path(path).stem().string());
  st.description = text(j, "description", path, "study");
  st.expected = text(j, "expected", path, "study");
  std::set<std::string> ids;
  const auto add = [&](StudyRun r, const std::string& where) {
    r.id = safe_id(r.id);
    if (!ids.insert(r.id).second) bad(path, where, "run id '" + r.id + "' is used twice");
    st.runs.push_back(std::move(r));
  };
  if (j.contains("runs")) {
    const json& runs = j.at("runs");
    if (!runs.is_array()) bad(path, "runs", "expected an array");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string where = "runs[" + std::to_string(i) + "]";
      StudyRun r;
      if (runs[i].is_string()) {
        r.scenario_path = runs[i].get<std::string>();
        r.id = fs::path(r.scenario_path).stem().string();
      } else {
        only_keys(runs[i], {"id", "scenario", "set"}, path, where);
        r.scenario_path = text(runs[i], "scenario", path, where);
        r.id =
            text(runs[i], "id", path, where,
                 r.scenario_path.empty() ? "run" + std::to_string(i + 1) : fs::path(r.scenario_path).stem().string());
        r.set = sets(runs[i], path, where);
      }
      if (!common.empty()) {
        r.set = with_common(r.set);
      }
      add(r, where);
    }
  }
  if (j.contains("grids")) {
    const json& grids = j.at("grids");
    if (!grids.is_array()) bad(path, "grids", "expected an array");
    for (std::size_t g = 0; g < grids.size(); ++g) {
      const std::string where = "grids[" + std::to_string(g) + "]";
      only_keys(grids[g], {"id", "scenario", "set", "vary"}, path, where);
      const std::string id = text(grids[g], "id", path, where, "grid" + std::to_string(g + 1));
      const std::string scenario = text(grids[g], "scenario", path, where);
      const auto base = with_common(sets(grids[g], path, where));
      if (!grids[g].contains("vary") || !grids[g].at("vary").is_object() || grids[g].at("vary").empty())
        bad(path, where + ".vary", "expected an object of dotted.path: [values]");
      std::vector<std::pair<std::string, std::vector<std::string>>> axes;
      std::size_t total = 1;
      for (auto it = grids[g].at("vary").begin(); it != grids[g].at("vary").end(); ++it) {
        if (!it->is_array() || it->empty()) bad(path, where + ".vary." + it.key(), "expected a non-empty array");
        std::vector<std::string> values;
        for (const auto& v : *it) values.push_back(v.dump());
        total *= values.size();
        if (total > 100000) bad(path, where + ".vary", "more than 100,000 runs in one grid");
        axes.emplace_back(it.key(), values);
      }
      for (std::size_t n = 0; n < total; ++n) {
        StudyRun r;
        r.scenario_path = scenario;
        r.set = base;
        r.id = id;
        std::size_t rest = n;  // the last axis varies fastest
        std::vector<std::size_t> index(axes.size());
        for (std::size_t k = axes.size(); k-- > 0;) {
          index[k] = rest % axes[k].second.size();
          rest /= axes[k].second.size();
        }
        for (std::size_t k = 0; k < axes.size(); ++k) {
          r.set.emplace_back(axes[k].first, axes[k].second[index[k]]);
          r.id += "_" + format_value(axes[k].second[index[k]]);
        }
        add(r, where);
      }
    }
  }
  if (j.contains("limits")) {
    const json& limits = j.at("limits");
    if (!limits.is_array()) bad(path, "limits", "expected an array");
    for (std::size_t i = 0; i < limits.size(); ++i) {
      const std::string where = "limits[" + std::to_string(i) + "]";
      const json& l = limits[i];
      only_keys(l, {"id", "scenario", "set", "vary", "from", "to", "measure", "tol"}, path, where);
      LimitSearch s;
      s.id = safe_id(text(l, "id", path, where, "limit" + std::to_string(i + 1)));
      s.scenario_path = text(l, "scenario", path, where);
      s.set = with_common(sets(l, path, where));
      s.vary = text(l, "vary", path, where);
      s.measure = text(l, "measure", path, where);
      if (s.vary.empty()) bad(path, where + ".vary", "missing: the dotted path of the field to vary");
      try {
        measure_index(s.measure);
      } catch (const InputError& e) {
        bad(path, where + ".measure", e.what());
      }
      for (const char* k : {"from", "to"})
        if (!l.contains(k) || !l.at(k).is_number()) bad(path, where + "." + k, "expected a number");
      s.from = l.at("from").get<double>();
      s.to = l.at("to").get<double>();
      if (l.contains("tol")) {
        if (!l.at("tol").is_number() || !(l.at("tol").get<double>() > 0.0))
          bad(path, where + ".tol", "expected a number > 0");
        s.tol = l.at("tol").get<double>();
      }
      st.limits.push_back(s);
    }
  }
  if (j.contains("sweeps")) {
    const json& sweeps = j.at("sweeps");
    if (!sweeps.is_array()) bad(path, "sweeps", "expected an array");
    std::set<std::string> sweep_ids;
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      const std::string where = "sweeps[" + std::to_string(i) + "]";
      const json& w = sweeps[i];
      only_keys(w, {"id", "scenario", "set", "vary", "from", "to", "step"}, path, where);
      Sweep sw;
      sw.id = safe_id(text(w, "id", path, where, "sweep" + std::to_string(i + 1)));
      if (!sweep_ids.insert(sw.id).second) bad(path, where + ".id", "sweep id '" + sw.id + "' is used twice");
      sw.scenario_path = text(w, "scenario", path, where);
      sw.set = with_common(sets(w, path, where));
      sw.vary = text(w, "vary", path, where, "speed_mph");
      for (const char* k : {"from", "to", "step"})
        if (!w.contains(k) || !w.at(k).is_number()) bad(path, where + "." + k, "expected a number");
      const double from = w.at("from"), to = w.at("to"), step = w.at("step");
      if (!(step > 0.0) || !(to >= from) || (to - from) / step > 1000)
        bad(path, where, "needs from <= to and step > 0, at most 1000 points");
      for (double v = from; v <= to + 1e-9 * std::max(1.0, std::fabs(to)); v += step) sw.values.push_back(v);
      st.sweeps.push_back(sw);
    }
  }
  if (st.runs.empty() && st.limits.empty() && st.sweeps.empty()) bad(path, "study", "no runs, grids, limits or sweeps");
  return st;
}

LimitResult find_limit(const LimitSearch& search, const std::string& base_dir) {
  const int mi = measure_index(search.measure);
  LimitResult out;
  out.search = search;
  const auto probe = [&](double v) {
    auto set = search.set;
    set.emplace_back(search.vary, num(v));
    const RunResult r = run_scenario(scenario_of(base_dir, search.scenario_path, set), {});
    const output::Measure& m = r.measures[static_cast<std::size_t>(mi)];
    out.probes.push_back({v, m.peak, m.crossed || r.stats.derailment.occurred});
    return out.probes.back().crossed;
  };
  double lo = search.from, hi = search.to;
  const bool at_lo = probe(lo), at_hi = probe(hi);
  out.bracket_low = lo;
  out.bracket_high = hi;
  if (at_lo == at_hi) {
    out.note = std::string("the measure is ") + (at_lo ? "crossed" : "not crossed") + " at both ends of the range";
    return out;
  }
  // the tolerance is bounded below by the range's scale, and the probes by a count, so the
  // search always ends
  const double floor = 1e-9 * std::max({std::fabs(search.from), std::fabs(search.to), 1.0});
  const double tol = std::max(search.tol, floor);
  for (int probes = 0; std::fabs(hi - lo) > tol && probes < 200; ++probes) {
    const double mid = 0.5 * (lo + hi);
    if (probe(mid) == at_lo)
      lo = mid;
    else
      hi = mid;
  }
  out.bracket_low = lo;
  out.bracket_high = hi;
  out.critical_value = 0.5 * (lo + hi);
  return out;
}

namespace {
json limit_json(const LimitResult& r) {
  json probes = json::array();
  for (const auto& p : r.probes) probes.push_back({{"value", p.value}, {"measure", p.measure}, {"crossed", p.crossed}});
  json set = json::object();
  for (const auto& [k, v] : r.search.set) set[k] = json::parse(v);
  return {{"id", r.search.id},
          {"scenario", r.search.scenario_path},
          {"set", set},
          {"vary", r.search.vary},
          {"measure", r.search.measure},
          {"from", r.search.from},
          {"to", r.search.to},
          {"tol", r.search.tol},
          {"critical_value", r.critical_value ? json(*r.critical_value) : json(nullptr)},
          {"bracket", {r.bracket_low, r.bracket_high}},
          {"note", r.note},
          {"runs", probes}};
}
}  // namespace

namespace {

// a finished run's result read back from its summary.json (for --resume); nullopt unless the
// file is whole and was made by the same scenario
std::optional<RunResult> finished_run(const fs::path& summary, const Scenario& s) try {
  std::error_code ec;
  if (!fs::exists(summary, ec)) return std::nullopt;
  RunResult r;
  static_cast<RunSummary&>(r) = read_summary(summary.string());
  if (to_json_string(r.scenario) != to_json_string(s)) return std::nullopt;
  r.peak_axle1_left_force_lbf = r.peak(output::Channel::axle1_left_lateral_force_lbf).max;
  return r;
} catch (const InputError&) {  // a damaged file: run again
  return std::nullopt;
}

// a finished limit search read back from its limit.json (for --resume)
std::optional<LimitResult> finished_limit(const fs::path& file, const LimitSearch& s, const json& expected) try {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || j.contains("error")) return std::nullopt;
  for (const char* k : {"scenario", "set", "vary", "measure", "from", "to", "tol"})
    if (!j.contains(k) || j.at(k) != expected.at(k)) return std::nullopt;
  LimitResult r;
  r.search = s;
  if (!j.at("critical_value").is_null()) r.critical_value = j.at("critical_value").get<double>();
  r.bracket_low = j.at("bracket").at(0);
  r.bracket_high = j.at("bracket").at(1);
  r.note = j.at("note");
  for (const json& p : j.at("runs")) r.probes.push_back({p.at("value"), p.at("measure"), p.at("crossed")});
  return r;
} catch (const json::exception&) {
  return std::nullopt;
}

}  // namespace

std::string limit_json_text(const LimitResult& r) { return limit_json(r).dump(2) + "\n"; }

SweepResult run_sweep(const Sweep& sweep, const std::string& base_dir) {
  SweepResult out;
  out.sweep = sweep;
  std::vector<std::pair<double, bool>> order;
  for (double v : sweep.values) order.emplace_back(v, true);
  for (std::size_t k = sweep.values.size(); k-- > 1;) order.emplace_back(sweep.values[k - 1], false);
  std::optional<model::State> last;
  for (const auto& [value, up] : order) {
    SweepPoint p;
    p.value = value;
    p.up = up;
    try {
      auto set = sweep.set;
      set.emplace_back(sweep.vary, num(value));
      set.emplace_back("run_out_ft", "0");
      const Scenario s = scenario_of(base_dir, sweep.scenario_path, set);
      if (s.track.perturbed_rail_lengths < 3 || !s.track.segments.empty())
        throw InputError("track.perturbed_rail_lengths",
                         "a sweep needs the lead-in and at least 3 perturbed rail lengths (no explicit segments)");
      RunOptions o;
      if (last) {
        o.initial_state = last;
        o.start_in = units::ft_to_in(s.track.rail_length_ft) * (s.track.lead_in_rail_lengths + 2);
        p.continued = true;
      }
      const RunResult r = run_scenario(s, o);
      p.ok = !r.stats.derailment.occurred;
      p.measures = r.measures;
      p.peak_axle1_left_force_lbf = r.peak_axle1_left_force_lbf;
      if (r.stats.derailment.occurred) p.error = "derailed";
      last = p.ok ? std::optional<model::State>(r.final_state) : std::nullopt;
    } catch (const NumericalError& e) {
      p.error = e.what();
      last.reset();
    }
    out.points.push_back(p);
  }
  return out;
}

namespace {
json sweep_json(const SweepResult& r) {
  json points = json::array();
  for (const auto& p : r.points) {
    json m = json::object();
    for (const auto& me : p.measures)
      if (me.seen) m[me.name] = {{"value", me.peak}, {"crossed", me.crossed}};
    points.push_back({{"value", p.value},
                      {"branch", p.up ? "up" : "down"},
                      {"continued", p.continued},
                      {"status", p.ok ? "ok" : (p.error == "derailed" ? "derailed" : "failed")},
                      {"error", p.error},
                      {"peak_axle1_left_lateral_force_lbf", p.peak_axle1_left_force_lbf},
                      {"measures", m}});
  }
  return {{"id", r.sweep.id}, {"scenario", r.sweep.scenario_path}, {"vary", r.sweep.vary}, {"points", points}};
}
}  // namespace

int run_study(const Study& study, const std::string& study_dir, const std::string& out_dir, int jobs,
              const Progress& progress, bool resume) {
  fs::create_directories(fs::path(out_dir) / "runs");
  std::vector<BatchItem> items;
  std::vector<std::string> load_errors(study.runs.size());
  std::vector<bool> loaded(study.runs.size(), false);
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    const StudyRun& r = study.runs[i];
    BatchItem item;
    try {
      item.scenario = scenario_of(study_dir, r.scenario_path, r.set);
      loaded[i] = true;
    } catch (const InputError& e) {
      load_errors[i] = e.what();
    }
    item.options.out_dir = (fs::path(out_dir) / "runs" / r.id).string();
    items.push_back(item);
  }
  // the runs that loaded and (with resume) have not finished before; a scenario that does not
  // load is a failed row, not an abort
  std::vector<BatchResult> results(items.size());
  std::vector<BatchItem> to_run;
  std::vector<std::size_t> where;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!loaded[i]) continue;
    if (resume)
      if (auto r = finished_run(fs::path(items[i].options.out_dir) / "summary.json", items[i].scenario)) {
        results[i].ok = true;
        results[i].run = *r;
        continue;
      }
    to_run.push_back(items[i]);
    where.push_back(i);
  }
  const auto done = run_batch(to_run, jobs, progress);
  for (std::size_t k = 0; k < done.size(); ++k) results[where[k]] = done[k];
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!loaded[i]) results[i].error = load_errors[i];

  // limit searches, in parallel with each other (each is a sequence of runs)
  std::vector<LimitResult> limits(study.limits.size());
  std::vector<std::string> limit_errors(study.limits.size());
  parallel_for(static_cast<int>(study.limits.size()), jobs, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    try {
      if (resume) {
        LimitResult blank;
        blank.search = study.limits[i];
        const fs::path file = fs::path(out_dir) / "limits" / study.limits[i].id / "limit.json";
        if (auto r = finished_limit(file, study.limits[i], limit_json(blank))) {
          limits[i] = *r;
          return;
        }
      }
      limits[i] = find_limit(study.limits[i], study_dir);
    } catch (const std::exception& e) {
      limits[i].search = study.limits[i];
      limit_errors[i] = e.what();
    }
  });

  // sweeps, in parallel with each other (each is a sequence of runs)
  std::vector<SweepResult> sweeps(study.sweeps.size());
  parallel_for(static_cast<int>(study.sweeps.size()), jobs, [&](int k) {
    sweeps[static_cast<std::size_t>(k)] = run_sweep(study.sweeps[static_cast<std::size_t>(k)], study_dir);
  });

  // results.csv and results.json
  std::vector<std::string> varied;
  for (const auto& r : study.runs)
    for (const auto& [k, v] : r.set)
      if (std::find(varied.begin(), varied.end(), k) == varied.end()) varied.push_back(k);
  const output::MeasureTracker names;
  std::ostringstream csv;
  csv << "id,status";
  for (const auto& k : varied) csv << ',' << csv_field(k);
  csv << ",peak_axle1_left_lateral_force_lbf";
  for (const auto& m : names.measures()) csv << ',' << m.name << ',' << m.name << "_crossed," << m.name << "_at_ft";
  csv << ",derailed_at_ft,error\n";
  json runs = json::array();
  int failed = 0;
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    const StudyRun& r = study.runs[i];
    const BatchResult& b = results[i];
    const std::string status = !b.ok ? "failed" : b.run.stats.derailment.occurred ? "derailed" : "ok";
    if (!b.ok) ++failed;
    std::map<std::string, std::string> vals;
    for (const auto& [k, v] : r.set) vals[k] = format_value(v);
    csv << csv_field(r.id) << ',' << status;
    for (const auto& k : varied) csv << ',' << csv_field(vals.count(k) ? vals[k] : "");
    json jr = {{"id", r.id}, {"status", status}, {"scenario", r.scenario_path}};
    json set = json::object();
    for (const auto& [k, v] : r.set) set[k] = json::parse(v);
    jr["set"] = set;
    if (b.ok) {
      csv << ',' << num(b.run.peak_axle1_left_force_lbf);
      json jm = json::object();
      for (const auto& m : b.run.measures) {
        csv << ',' << num(m.peak) << ',' << (m.crossed ? "true" : "false") << ',' << num(m.peak_at_ft);
        jm[m.name] = {{"value", m.peak}, {"crossed", m.crossed}, {"at_ft", m.peak_at_ft}};
      }
      const auto& dr = b.run.stats.derailment;
      csv << ',' << (dr.occurred ? num(units::in_to_ft(dr.distance)) : "") << ",\n";
      jr["wall_time_s"] = b.run.wall_time_s;
      jr["peak_axle1_left_lateral_force_lbf"] = b.run.peak_axle1_left_force_lbf;
      jr["measures"] = jm;
      jr["derailed_at_ft"] = dr.occurred ? json(units::in_to_ft(dr.distance)) : json(nullptr);
      jr["name"] = b.run.scenario.name;
      jr["description"] = b.run.scenario.description;
    } else {
      csv << ',';
      for (std::size_t k = 0; k < names.measures().size(); ++k) csv << ",,,";
      csv << ',' << csv_field(b.error) << '\n';
      jr["error"] = b.error;
    }
    runs.push_back(jr);
  }
  json jl = json::array();
  fs::create_directories(fs::path(out_dir) / "limits");
  for (std::size_t i = 0; i < limits.size(); ++i) {
    json l = limit_json(limits[i]);
    if (!limit_errors[i].empty()) {
      l["error"] = limit_errors[i];
      ++failed;
    }
    fs::create_directories(fs::path(out_dir) / "limits" / limits[i].search.id);
    io::write_file_whole((fs::path(out_dir) / "limits" / limits[i].search.id / "limit.json").string(), l.dump(2) + "\n");
    jl.push_back(l);
  }
  io::write_file_whole((fs::path(out_dir) / "results.csv").string(), csv.str());
  json js = json::array();
  // a sweep point that fails (the car leaving the model's range on a branch) is a result of the
  // sweep, recorded with its message; the study's count of failures is of runs and limits
  for (const auto& sw : sweeps) js.push_back(sweep_json(sw));
  io::write_file_whole((fs::path(out_dir) / "results.json").string(),
                   json{{"study", study.name},
                        {"description", study.description},
                        {"runs", runs},
                        {"limits", jl},
                        {"sweeps", js}}
                           .dump(2) +
                       "\n");
  return failed;
}

std::array<AxleSteady, 4> steady_curving(const Scenario& s) {
  const Prepared p(s);
  const model::InputVector u = p.start_inputs();
  const integrate::SteadyState st = integrate::solve_steady(p.model, u);
  model::Data d;
  model::evaluate(p.model, st.x, u, d);
  std::array<AxleSteady, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const auto& w = d.wheelset[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = {w.force_left,
                                        w.force_right,
                                        d.load_left[static_cast<std::size_t>(i / 2)],
                                        d.load_right[static_cast<std::size_t>(i / 2)],
                                        units::rad_to_deg(d.local[model::axle_yaw_connection(i)]),
                                        d.local[model::axle_lateral_connection(i)],
                                        w.yaw_moment};
  }
  return out;
}

}  // namespace simcar
