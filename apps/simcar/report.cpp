// The study report page: see report.hpp.
#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "report_page_js.hpp"  // generated from report_page.js
#include "simcar/core/error.hpp"
#include "simcar/run/expected.hpp"
#include "simcar/run/summary.hpp"
#include "simcar/io/files.hpp"
#include "html.hpp"
#include "simcar/version.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// the channels a run's trace keeps for the page (every tenth row of timeseries.csv)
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

json read_trace(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) return nullptr;
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::vector<int> pick;
  json columns = json::array();
  for (const char* c : kTraceChannels) {
    const auto it = std::find(names.begin(), names.end(), c);
    if (it == names.end()) return nullptr;
    pick.push_back(static_cast<int>(it - names.begin()));
    columns.push_back(c);
  }
  json rows = json::array();
  std::string line;
  for (long k = 0; std::getline(in, line); ++k) {
    if (k % 10 != 0) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) v.push_back(std::strtod(f.c_str(), nullptr));
    json row = json::array();
    for (int p : pick)
      row.push_back(p < static_cast<int>(v.size()) ? std::round(v[static_cast<std::size_t>(p)] * 1e4) / 1e4 : 0.0);
    rows.push_back(row);
  }
  return {{"columns", columns}, {"rows", rows}};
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

void write_report(const std::string& out_dir, const std::string& expected_path) {
  const fs::path dir(out_dir);
  std::ifstream in(dir / "results.json");
  if (!in) throw InputError((dir / "results.json").string(), "no study results to report");
  const json results = json::parse(in);

  // the runs, with the fields the plots group by and their traces: the traces of the first
  // kTracedRuns runs only, so that the page (and the memory that builds it) stays bounded for
  // studies of thousands of runs; every run's numbers are in results.csv and its own folder
  constexpr std::size_t kTracedRuns = 400;
  std::size_t traced = 0;
  json runs = json::array();
  for (const json& r : results.at("runs")) {
    json e = {{"id", r.at("id")}, {"status", r.at("status")}, {"description", r.value("description", "")}};
    if (r.at("status") != "failed") {
      const fs::path sp = dir / "runs" / r.at("id").get<std::string>() / "summary.json";
      std::error_code ec;
      if (fs::exists(sp, ec)) {
        const RunSummary s = read_summary(sp.string());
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
      e["trace"] = traced++ < kTracedRuns ? read_trace(dir / "runs" / r.at("id").get<std::string>() / "timeseries.csv")
                                          : json(nullptr);
    }
    runs.push_back(e);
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
      rows.push_back({r.section, r.statement, r.report, r.ours, r.verdict,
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
  std::string payload = data.dump();
  // keep the embedded JSON from closing its script element
  for (std::size_t p = 0; (p = payload.find("</", p)) != std::string::npos; p += 3) payload.replace(p, 2, "<\\/");

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>simcar: "
       << esc(results.value("study", "study")) << "</title><style>"
       << "body{font-family:sans-serif;margin:1.5em;max-width:1500px}table{border-collapse:collapse;margin:1em 0}"
       << "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:left}"
       << "tr.agrees td:nth-child(5){color:#1a7f1a}tr.differs td:nth-child(5){color:#b00;font-weight:bold}"
       << "tr.calibrated td:nth-child(5){color:#a60}svg.plot{margin:4px;border:1px solid #eee}"
       << ".title{font-size:12px;font-weight:bold}.tick{font-size:10px;fill:#555}.label{font-size:11px}"
       << ".legend{font-size:10px}.frame{fill:none;stroke:#999}</style></head><body>\n"
       << "<h1>simcar: " << esc(results.value("study", "study")) << "</h1><p>" << esc(results.value("description", ""))
       << "</p><p>simcar " << version_string() << ". " << runs.size() << " runs, " << limit.size()
       << " limit searches. Stated results: " << agree << " agree, " << differ << " differ.</p>\n"
       << "<h2>The report's stated results</h2>" << table.str() << "\n<h2>Gauge limits (§6.1.3)</h2>"
       << gauge_table.str() << "\n<h2>Critical sinusoid amplitudes (§6.1.5)</h2>" << sine_table.str()
       << "\n<h2>Time histories (Figs. 5.2-1 to 5.2-11)</h2><p>run <select id=\"run-select\"></select> <span "
          "id=\"history-title\"></span></p><div id=\"histories\"></div>\n<h2>The study</h2><div "
          "id=\"study-plots\"></div>\n"
       << "<script>window.SIMCAR_DATA=" << payload << ";</script>\n<script>" << kReportPageJs << "</script>\n"
       << "</body></html>\n";
  io::write_file_whole((dir / "report.html").string(), html.str());
}

}  // namespace simcar
