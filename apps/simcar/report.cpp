// The study report page: see report.hpp.
#include "report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/run/batch.hpp"
#include "simcar/run/expected.hpp"
#include "simcar/run/summary.hpp"
#include "simcar/scenario/scenario.hpp"
#include "simcar/track/geometry.hpp"
#include "simcar/core/units.hpp"
#include "simcar/io/files.hpp"
#include "simcar/io/number.hpp"
#include "html.hpp"
#include "simcar/version.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// the channels a run's trace keeps for the page (distance first)
const char* kTraceChannels[] = {"distance_ft",
                                "axle1_lateral_in",
                                "axle1_semi_clearance_in",
                                "axle1_left_lateral_force_lbf",
                                "axle1_right_lateral_force_lbf",
                                "axle1_left_l_over_v",
                                "axle1_right_l_over_v",
                                "truck_a_left_wheel_vertical_force_lbf",
                                "truck_a_right_wheel_vertical_force_lbf",
                                "axle1_left_flange_overlap_in",
                                "axle1_right_flange_overlap_in",
                                "axle1_left_force_per_drop_distance_lbf_per_in",
                                "axle1_right_drop_distance_in",
                                "body_roll_deg"};

// A trace keeps every row of timeseries.csv when it has at most kTraceRows; a longer one is cut
// into kTraceRows / 2 buckets of consecutive rows, and each bucket gives two rows: per channel its
// smallest and largest value in the order they occur, at the bucket's first and last distance.
// So every peak keeps its value (drawn at most one bucket from where it was), and a trace stays
// bounded whatever the run's length and output interval (docs/study.md "The report page").
constexpr std::size_t kTraceRows = 1000;

// a value of the page's data: rounded to 1e-4 and to 6 significant digits, null when not finite
void put_number(std::string& o, double v) {
  if (!std::isfinite(v)) {
    o += "null";
    return;
  }
  const double r = std::round(v * 1e4) / 1e4;
  char buf[32];
  o.append(buf, io::format_general(buf, r == 0.0 ? 0.0 : r, 6));  // printf's %.6g
}
void put_array(std::string& o, const std::vector<double>& v) {
  o += '[';
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) o += ',';
    put_number(o, v[k]);
  }
  o += ']';
}

// The rail joints of a run's track between two distances (ft): the library's own positions
// (track::Geometry::joints: the joints of the laid-out segments, from the rail length and the
// stagger). None for a geometry file's track (its joints are not the model's).
std::optional<std::pair<std::vector<double>, std::vector<double>>> joints_ft(const Scenario& s, double from_ft,
                                                                             double to_ft) {
  if (!s.track.geometry_file.empty()) return std::nullopt;
  track::TrackSpec spec = track_spec(s, s.vehicle);
  spec.random.reset();  // the joints do not depend on the random track: not generated for this
  const track::Geometry g(spec);
  std::pair<std::vector<double>, std::vector<double>> out;
  for (bool left : {true, false})
    for (double j : g.joints(left, units::ft_to_in(from_ft), units::ft_to_in(to_ft)))
      (left ? out.first : out.second).push_back(units::in_to_ft(j));
  return out;
}

// The trace of a run as the page's JSON text ({"columns", "values": one array per column, "rows":
// rows of the file, "bucket": rows per bucket (1: every row), "joints": {"left", "right"} ft or
// null}), or nullopt when the file is missing or lacks a channel.
std::optional<std::string> read_trace(const fs::path& csv, const Scenario* scenario) {
  std::ifstream in(csv, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  // the file in one read (a run's is 2 MB), into a buffer each thread keeps for its next run: a
  // fresh one per run was zero-filled and faulted in page by page (the report study's page:
  // 0.69-0.76 s wall and 0.24-0.30 s system time with it, 0.66-0.67 s and 0.16-0.20 s without)
  thread_local std::string text;
  text.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) return std::nullopt;
  const std::size_t header_end = std::min(text.find('\n'), text.size());
  std::vector<std::string> names;
  std::stringstream hs(text.substr(0, header_end));
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::vector<std::size_t> pick;
  for (const char* c : kTraceChannels) {
    const auto it = std::find(names.begin(), names.end(), c);
    if (it == names.end()) return std::nullopt;
    pick.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  const std::size_t nc = pick.size();
  std::vector<std::vector<double>> col(nc);
  // every row's fields up to the last channel kept, only the kept ones parsed (a missing or
  // unreadable field reads as 0); std::from_chars gives strtod's value, correctly rounded
  const std::size_t last_field = *std::max_element(pick.begin(), pick.end());
  std::vector<char> wanted(last_field + 1, 0);
  for (std::size_t f : pick) wanted[f] = 1;
  std::vector<double> v(last_field + 1);
  const char* const end = text.data() + text.size();
  for (const char* line = text.data() + std::min(header_end + 1, text.size()); line < end;) {
    const char* eol = static_cast<const char*>(std::memchr(line, '\n', static_cast<std::size_t>(end - line)));
    if (eol == nullptr) eol = end;
    std::fill(v.begin(), v.end(), 0.0);
    const char* q = line;
    for (std::size_t k = 0; k <= last_field; ++k) {
      const char* comma = static_cast<const char*>(std::memchr(q, ',', static_cast<std::size_t>(eol - q)));
      const char* field_end = comma == nullptr ? eol : comma;
      if (wanted[k] && std::from_chars(q, field_end, v[k]).ec != std::errc()) v[k] = 0.0;
      if (comma == nullptr) break;
      q = comma + 1;
    }
    for (std::size_t c = 0; c < nc; ++c) col[c].push_back(v[pick[c]]);
    line = eol + 1;
  }
  const std::size_t n = col[0].size();
  const std::size_t buckets = kTraceRows / 2;
  const std::size_t bucket = n <= kTraceRows ? 1 : (n + buckets - 1) / buckets;
  if (bucket > 1) {
    std::vector<std::vector<double>> out(nc);
    for (std::size_t b0 = 0; b0 < n; b0 += bucket) {
      const std::size_t b1 = std::min(n, b0 + bucket);
      if (b1 - b0 == 1) {
        for (std::size_t c = 0; c < nc; ++c) out[c].push_back(col[c][b0]);
        continue;
      }
      out[0].push_back(col[0][b0]);
      out[0].push_back(col[0][b1 - 1]);
      for (std::size_t c = 1; c < nc; ++c) {
        const auto first = col[c].begin() + static_cast<std::ptrdiff_t>(b0),
                   last = col[c].begin() + static_cast<std::ptrdiff_t>(b1);
        const auto [lo, hi] = std::minmax_element(first, last);
        out[c].push_back(lo < hi ? *lo : *hi);
        out[c].push_back(lo < hi ? *hi : *lo);
      }
    }
    col.swap(out);
  }
  std::string o =
      "{\"columns\":" + json(std::vector<std::string>(std::begin(kTraceChannels), std::end(kTraceChannels))).dump() +
      ",\"rows\":" + std::to_string(n) + ",\"bucket\":" + std::to_string(bucket) + ",\"values\":[";
  for (std::size_t c = 0; c < nc; ++c) {
    if (c) o += ',';
    put_array(o, col[c]);
  }
  o += "],\"joints\":";
  const auto joints = scenario != nullptr && n > 0 ? joints_ft(*scenario, col[0].front(), col[0].back()) : std::nullopt;
  if (joints) {
    o += "{\"left\":";
    put_array(o, joints->first);
    o += ",\"right\":";
    put_array(o, joints->second);
    o += '}';
  } else {
    o += "null";
  }
  return o + '}';
}

std::string esc(const std::string& s) { return html_escape(s); }

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

struct Row {
  std::string section, statement, report, ours, verdict, note, before, before_verdict;
};

}  // namespace

void write_report(const std::string& out_dir, const std::string& expected_path, int jobs) {
  const fs::path dir(out_dir);
  std::ifstream in(dir / "results.json");
  if (!in) throw InputError((dir / "results.json").string(), "no study results to report");
  const json results = json::parse(in);

  // the runs, with the fields the plots group by and their traces: the traces of the first
  // kTracedRuns runs only, so that the page (and the memory that builds it) stays bounded for
  // studies of thousands of runs; every run's numbers are in results.csv and its own folder
  constexpr std::size_t kTracedRuns = 400;
  const json& result_runs = results.at("runs");
  const std::size_t nr = result_runs.size();
  std::vector<json> entries(nr);
  std::vector<std::optional<std::string>> run_traces(nr);
  std::vector<std::size_t> traced_before(nr);  // runs not failed before each: the first kTracedRuns are traced
  for (std::size_t i = 0, traced = 0; i < nr; ++i) {
    traced_before[i] = traced;
    if (result_runs[i].at("status") != "failed") ++traced;
  }
  // each run's entry and trace on its own (a summary and a timeseries.csv read, in parallel
  // over `jobs`), then put together in the study's order
  parallel_for(static_cast<int>(nr), jobs, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    const json& r = result_runs[i];
    json e = {{"id", r.at("id")}, {"status", r.at("status")}, {"description", r.value("description", "")}};
    if (r.at("status") != "failed") {
      const fs::path sp = dir / "runs" / r.at("id").get<std::string>() / "summary.json";
      std::error_code ec;
      std::optional<RunSummary> summary;
      if (fs::exists(sp, ec)) {
        summary = read_summary(sp.string());
        const RunSummary& s = *summary;
        const TrackScenario& t = s.scenario.track;
        e["curve_deg"] = t.curve_deg;
        e["gauge_min_in"] = t.gauge_min_in;
        e["gauge_max_in"] = t.gauge_max_in;
        e["crosslevel_cusp_in"] = t.crosslevel_cusp_in;
        e["sine_wavelength_ft"] = t.sine_wavelength_ft;
        e["sine_double_amplitude_in"] = t.sine_double_amplitude_in;
        e["mu"] = s.scenario.wheel_rail.friction;
        e["speed_mph"] = s.scenario.speed_mph;
        e["peak_force"] = s.peak(output::Channel::axle1_left_lateral_force_lbf).max;
        e["inner_l_over_v"] = s.peak(output::Channel::axle1_right_l_over_v).max;
        e["roll"] = s.measure(output::MeasureId::roll_exceeds_5deg).peak;
        e["measures"] = json::parse(summary_json_text(s)).at("measures");  // as summary.json writes them
        const double cusp = t.gauge_max_in - t.gauge_min_in;
        e["kind"] = t.sine_double_amplitude_in > 0 ? "sine"
                    : t.crosslevel_cusp_in > 0     ? (t.curve_deg == 0.0 ? "rock" : "xlevel")
                    : cusp > 0                     ? "cusp"
                                                   : "steady";
      }
      if (traced_before[i] < kTracedRuns)
        run_traces[i] = read_trace(dir / "runs" / r.at("id").get<std::string>() / "timeseries.csv",
                                   summary ? &summary->scenario : nullptr);
    }
    entries[i] = std::move(e);
  });
  json runs = json::array();
  std::string traces = "{";  // run id -> trace (JSON text, read_trace), for window.SIMCAR_TRACES
  for (std::size_t i = 0; i < nr; ++i) {
    if (run_traces[i])
      traces += (traces.size() > 1 ? "," : "") + json(result_runs[i].at("id")).dump() + ":" + *run_traces[i];
    runs.push_back(std::move(entries[i]));
  }
  std::map<std::string, json> limit;
  for (const json& l : results.at("limits")) limit[l.at("id").get<std::string>()] = l;
  const auto lim = [&](const std::string& id) -> std::optional<double> {
    const auto it = limit.find(id);
    if (it == limit.end() || it->second.at("critical_value").is_null()) return std::nullopt;
    return it->second.at("critical_value").get<double>();
  };

  // --- the comparison with every stated result: data (run/expected.hpp) -------------------------
  std::vector<Row> rows;
  if (!expected_path.empty())
    for (const StatedResult& r : compare_stated_results(out_dir, expected_path))
      rows.push_back(
          {r.section, r.statement, r.report, r.ours, r.verdict,
           r.verdict == r.expected_verdict || r.verdict == "n/a"
               ? r.note
               : r.note + (r.note.empty() ? "" : "; ") + "CHANGED: the expected file says " + r.expected_verdict,
           r.before, r.before_verdict});

  // --- the limit tables beside the report's -------------------------------------------------
  json gauge_limits = json::array(), sine_limits = json::array();
  std::ostringstream gauge_table, sine_table;
  gauge_table << "<table><tr><th>curve, deg</th><th>simcar, min 56.0 in</th><th>simcar, min 56.5 in</th><th>report "
                 "(§6.1.3)</th></tr>";
  json p560 = json::array(), p565 = json::array();
  for (int c : {0, 3, 5, 8, 10, 12, 15}) {
    const auto a = lim("gauge-" + std::to_string(c) + "deg-min560"),
               b = lim("gauge-" + std::to_string(c) + "deg-min565");
    if (!a && !b) continue;
    if (a) p560.push_back({c, *a});
    if (b) p565.push_back({c, *b});
    const char* rep = c <= 5 ? "56.0 to 57.75" : c <= 10 ? "56.5 to 57.75" : "56.5 to 57.5";
    gauge_table << "<tr><td>" << c << "</td><td>" << (a ? fmt(*a, 4) : "none in range") << "</td><td>"
                << (b ? fmt(*b, 4) : "none in range") << "</td><td>" << rep << "</td></tr>";
  }
  gauge_table << "</table>";
  gauge_limits.push_back({{"gauge_min_in", 56.0}, {"points", p560}});
  gauge_limits.push_back({{"gauge_min_in", 56.5}, {"points", p565}});
  const json gauge_report = json::array({{0, 57.75}, {5, 57.75}, {10, 57.75}, {10, 57.5}, {15, 57.5}});
  sine_table << "<table><tr><th>curve, deg</th><th>wavelength, ft</th><th>simcar, in p/p</th><th>report (§6.1.5), in "
                "p/p</th></tr>";
  const std::map<int, std::map<int, double>> report_sine{{0, {{39, 1.33}, {50, 1.25}, {75, 3.25}, {90, 4.5}}},
                                                         {5, {{39, 1.0}, {50, 1.25}, {75, 3.25}, {90, 4.5}}},
                                                         {10, {{50, 1.0}, {75, 2.7}, {90, 3.75}}}};
  json sine_report = json::array();
  for (const auto& [c, wls] : report_sine) {
    json ours = json::array(), theirs = json::array();
    for (const auto& [wl, rep] : wls) {
      const auto v = lim("sine-" + std::to_string(c) + "deg-" + std::to_string(wl) + "ft");
      theirs.push_back({wl, rep});
      if (v) ours.push_back({wl, *v});
      sine_table << "<tr><td>" << c << "</td><td>" << wl << "</td><td>" << (v ? fmt(*v, 3) : "-") << "</td><td>" << rep
                 << "</td></tr>";
    }
    sine_limits.push_back({{"curve_deg", c}, {"points", ours}});
    sine_report.push_back({{"curve_deg", c}, {"points", theirs}});
  }
  sine_table << "</table>";

  const json data = {{"runs", runs},
                     {"sweeps", results.value("sweeps", json::array())},
                     {"gauge_limits", gauge_limits},
                     {"gauge_report", gauge_report},
                     {"sine_limits", sine_limits},
                     {"sine_report", sine_report}};
  int agree = 0, differ = 0;
  std::ostringstream table;
  table << "<table><tr><th>§</th><th>stated result</th><th>report</th><th>simcar</th><th>verdict</th><th>note</th>"
           "<th>before (simcar 0.1)</th><th>verdict before</th></tr>";
  for (const Row& r : rows) {
    agree += r.verdict == "agrees";
    differ += r.verdict == "differs";
    table << "<tr class=\"" << r.verdict << "\"><td>" << r.section << "</td><td>" << esc(r.statement) << "</td><td>"
          << esc(r.report) << "</td><td>" << esc(r.ours) << "</td><td>" << r.verdict << "</td><td>" << esc(r.note)
          << "</td><td>" << esc(r.before) << "</td><td>" << esc(r.before_verdict) << "</td></tr>";
  }
  table << "</table>";
  const std::string payload = script_safe(data.dump());
  traces += '}';
  traces = script_safe(std::move(traces));

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>simcar: "
       << esc(results.value("study", "study")) << "</title><style>"
       << "body{font-family:sans-serif;margin:1.5em;max-width:1500px}table{border-collapse:collapse;margin:1em 0}"
       << "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:left}"
       << "tr.agrees td:nth-child(5){color:#1a7f1a}tr.differs td:nth-child(5){color:#b00;font-weight:bold}"
       << "tr.calibrated td:nth-child(5){color:#a60}#run-overlay{vertical-align:top}" << plot_style()
       << "</style></head><body>\n"
       << "<h1>simcar: " << esc(results.value("study", "study")) << "</h1><p>" << esc(results.value("description", ""))
       << "</p><p>simcar " << version_string() << ". " << runs.size() << " runs, " << limit.size()
       << " limit searches. Stated results: " << agree << " agree, " << differ << " differ.</p>\n"
       << "<h2>The report's stated results</h2>" << table.str() << "\n<h2>Gauge limits (§6.1.3)</h2>"
       << gauge_table.str() << "\n<h2>Critical sinusoid amplitudes (§6.1.5)</h2>" << sine_table.str()
       << "\n<h2>Time histories (Figs. 5.2-1 to 5.2-11)</h2><p>run <select id=\"run-select\"></select> <span "
          "id=\"history-title\"></span></p><p>overlay runs (ctrl-click to pick several) <select id=\"run-overlay\" "
          "multiple size=\"4\"></select> <button id=\"overlay-clear\">no overlay</button></p><div "
          "id=\"histories\"></div>\n<h2>The study</h2><div id=\"study-plots\"></div>\n"
       << "<script>window.SIMCAR_DATA=" << payload << ";\nwindow.SIMCAR_TRACES=";
  // the traces (most of the page) appended once, into a page sized beforehand: the page and the
  // traces are the only copies held (docs/performance.md)
  const std::string tail = ";</script>\n" + page_scripts_html(page_scripts::kReportPageJs) + "</body></html>\n";
  std::string page = html.str();
  page.reserve(page.size() + traces.size() + tail.size());
  page += traces;
  std::string().swap(traces);
  page += tail;
  io::write_file_whole((dir / "report.html").string(), page);
}

}  // namespace simcar
