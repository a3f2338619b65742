// The envelope page: see envelope_page.hpp.
#include "envelope_page.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "html.hpp"
#include "simcar/version.hpp"

namespace simcar {

using nlohmann::json;

namespace {

std::string esc(const std::string& s) { return html_escape(s); }

std::string fmt(const json& v, int digits = 4) {
  if (v.is_null()) return "-";
  std::ostringstream s;
  s.precision(digits);
  s << v.get<double>();
  return s.str();
}

std::string list(const json& a) {
  std::string o;
  for (const auto& x : a) o += (o.empty() ? "" : ", ") + (x.is_string() ? x.get<std::string>() : x.dump());
  return o;
}

}  // namespace

std::string envelope_page_html(const std::string& envelope_json) {
  const json e = json::parse(envelope_json);
  const json& sc = e.at("scenario");
  std::ostringstream tables;
  for (const auto& name : e.at("variables")) {
    bool first = true;
    for (const auto& c : e.at("cells")) {
      if (c.at("variable") != name) continue;
      if (first) {
        tables << "<h2>" << esc(name.get<std::string>()) << ": " << esc(c.at("description").get<std::string>())
               << "</h2><p>search range " << fmt(c.at("from")) << " to " << fmt(c.at("to")) << " in, tolerance "
               << fmt(c.at("tol")) << " in</p><table><tr><th>curve, deg</th><th>limit, in</th><th>safe / trips at</th>"
               << "<th>at mph</th><th>tripped by</th>";
        for (int k = 1; k <= 5; ++k) tables << "<th>class " << k << "</th>";
        tables << "</tr>";
        first = false;
      }
      const bool beyond = c.at("limit_at_range_end").get<bool>();
      tables << "<tr><td>" << fmt(c.at("curve_deg")) << "</td><td>" << (beyond ? "&ge; " : "") << fmt(c.at("limit"))
             << (c.contains("error") ? " (failed: " + esc(c.at("error").get<std::string>().substr(0, 200)) + ")" : "")
             << "</td><td>" << fmt(c.at("safe")) << " / " << fmt(c.at("trips")) << "</td><td>"
             << fmt(c.at("governing_speed_mph")) << "</td><td>" << esc(list(c.at("tripped_by"))) << "</td>";
      for (const auto& v : c.at("classes")) {
        const std::string verdict = v.at("verdict");
        std::string margin = "";
        if (!v.at("margin").is_null()) {
          const double m = v.at("margin");
          std::ostringstream s;
          s.precision(3);
          s << (v.at("margin_at_least").get<bool>() ? "&ge; " : "") << (m >= 0 ? "+" : "") << m;
          margin = s.str();
        }
        tables << "<td class=\"" << verdict << "\" title=\"" << esc(v.at("governing_rule").get<std::string>())
               << "\">allows " << (v.at("allowance_at_range_end").get<bool>() ? "&ge; " : "") << fmt(v.at("allowance"))
               << "<br><b>" << verdict << "</b> " << margin << "</td>";
      }
      tables << "</tr>";
    }
    if (!first) tables << "</table>";
  }
  const std::string payload = script_safe(e.dump());
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>simcar envelope: "
       << esc(sc.value("name", "")) << "</title><style>"
       << "body{font-family:sans-serif;margin:1.5em;max-width:1500px}table{border-collapse:collapse;margin:1em 0}"
       << "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:left;vertical-align:top}"
       << "td.keeps{background:#e6f4e6}td.does_not_keep{background:#f8dede}td.undecided{background:#fff3d6}"
       << "td.no_speed,td.not_applicable{color:#777}" << plot_style() << "</style></head><body>\n"
       << "<h1>simcar envelope: " << esc(sc.value("name", "")) << "</h1><p>" << esc(sc.value("description", ""))
       << "</p><p>simcar " << version_string() << ". Speeds " << esc(list(e.at("speeds_mph"))) << " mph; curvatures "
       << esc(list(e.at("curves_deg"))) << " deg; criteria: " << esc(list(e.at("criteria"))) << ". " << e.at("runs")
       << " runs, " << e.at("resumed_searches") << " searches read back, " << e.at("failed_searches")
       << " failed.</p>\n<p>The limit is the largest value of the variable at which no criterion trips at any speed of "
          "the range (the midpoint of the final bracket; the table gives the bracket). A class <b>keeps</b> the car on "
          "the rail when the car was run at the class's allowance, or beyond it, at every speed of the range the class "
          "allows (49 CFR 213.9) without a trip; it <b>does not keep</b> it when a run tripped at or below the "
          "allowance; <b>undecided</b>: the allowance lies inside the final bracket. The margin is the limit less the "
          "allowance. The allowance is the largest value of the variable alone that the 49 CFR 213 check of the class "
          "passes (the rule it stops at: hover a cell). docs/envelope.md gives the rules.</p>\n"
       << "<div id=\"plots\"></div>\n"
       << tables.str() << "\n<script>window.SIMCAR_ENVELOPE=" << payload << ";</script>\n"
       << page_scripts_html(page_scripts::kEnvelopePageJs) << "</body></html>\n";
  return html.str();
}

}  // namespace simcar
