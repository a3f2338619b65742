// The envelope page: see envelope_page.hpp.
#include "envelope_page.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "html.hpp"
#include "simcar/version.hpp"

namespace simcar {

using nlohmann::json;

namespace {

// the page's script: the plotting of report_page.js (plain SVG, no library), with the
// envelope's plots and the checks the headless test reads from <body>
const char* kEnvelopePageJs = R"SIMCARJS(
(function () {
  'use strict';
  const D = window.SIMCAR_ENVELOPE;
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const NS = 'http://www.w3.org/2000/svg';
  const colors = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf', '#7f7f7f'];
  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  // plot(container, {title, x, y, series: [{name, points, scatter, line, dash, marker}]})
  function plot(container, spec) {
    const W = 520, H = 320, L = 62, R = 150, T = 28, B = 44;
    const svg = el('svg', {width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: 'plot'});
    container.appendChild(svg);
    let pts = [];
    spec.series.forEach((s) => (pts = pts.concat(s.points)));
    pts = pts.filter((p) => isFinite(p[0]) && isFinite(p[1]));
    el('text', {x: (W - R) / 2 + 20, y: 16, 'text-anchor': 'middle', class: 'title'}, svg).textContent = spec.title;
    if (!pts.length) {
      el('text', {x: W / 2, y: H / 2, 'text-anchor': 'middle'}, svg).textContent = 'no data';
      return svg;
    }
    let x0 = Math.min(...pts.map((p) => p[0])), x1 = Math.max(...pts.map((p) => p[0]));
    let y0 = Math.min(...pts.map((p) => p[1])), y1 = Math.max(...pts.map((p) => p[1]));
    if (x1 === x0) { x0 -= 1; x1 += 1; }
    if (y1 === y0) { y0 -= 1; y1 += 1; }
    const pad = 0.06 * (y1 - y0); y0 -= pad; y1 += pad;
    const xp = 0.04 * (x1 - x0); x0 -= xp; x1 += xp;
    const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
    const sy = (y) => H - B - ((y - y0) / (y1 - y0)) * (H - T - B);
    el('rect', {x: L, y: T, width: W - L - R, height: H - T - B, class: 'frame'}, svg);
    for (let i = 0; i <= 4; i++) {
      const xv = x0 + ((x1 - x0) * i) / 4, yv = y0 + ((y1 - y0) * i) / 4;
      el('text', {x: sx(xv), y: H - B + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = +xv.toPrecision(3);
      el('text', {x: L - 4, y: sy(yv) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = +yv.toPrecision(3);
    }
    el('text', {x: (L + W - R) / 2, y: H - 8, 'text-anchor': 'middle', class: 'label'}, svg).textContent = spec.x;
    el('text', {x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', class: 'label',
      transform: `rotate(-90 12 ${(T + H - B) / 2})`}, svg).textContent = spec.y;
    spec.series.forEach((s, i) => {
      const c = s.color || colors[i % colors.length];
      const ps = s.points.filter((p) => isFinite(p[0]) && isFinite(p[1]));
      if (s.line !== false && ps.length) {
        // a class allowance is a horizontal line over the plot's width where it is the same at every curvature
        const flat = s.dash && ps.every((p) => p[1] === ps[0][1]);
        const line = flat ? [[x0, ps[0][1]], [x1, ps[0][1]]] : ps;
        el('path', {d: line.map((p, k) => (k ? 'L' : 'M') + sx(p[0]).toFixed(1) + ' ' + sy(p[1]).toFixed(1)).join(''),
          stroke: c, fill: 'none', 'stroke-width': s.dash ? 1.2 : 1.8, 'stroke-dasharray': s.dash ? '6 3' : '',
          class: 'datum'}, svg);
      }
      if (s.scatter)
        ps.forEach((p) => el(s.marker === 'open' ? 'rect' : 'circle', s.marker === 'open'
          ? {x: sx(p[0]) - 3.5, y: sy(p[1]) - 3.5, width: 7, height: 7, fill: 'white', stroke: c, class: 'datum'}
          : {cx: sx(p[0]), cy: sy(p[1]), r: 3.5, fill: c, class: 'datum'}, svg));
      el('text', {x: W - R + 8, y: T + 10 + 14 * i, fill: c, class: 'legend'}, svg).textContent = s.name;
    });
    return svg;
  }
  function main() {
    const box = document.getElementById('plots');
    D.variables.forEach((name) => {
      const cells = D.cells.filter((c) => c.variable === name).sort((a, b) => a.curve_deg - b.curve_deg);
      if (!cells.length) return;
      const series = [
        {name: 'car: limit', scatter: true, color: '#000',
          points: cells.filter((c) => c.limit !== null && !c.limit_at_range_end).map((c) => [c.curve_deg, c.limit])},
        {name: 'car: no trip to range end', scatter: true, line: false, marker: 'open', color: '#000',
          points: cells.filter((c) => c.limit_at_range_end).map((c) => [c.curve_deg, c.limit])},
        {name: 'car: trips at range start', scatter: true, line: false, color: '#b00',
          points: cells.filter((c) => c.safe === null && c.trips !== null).map((c) => [c.curve_deg, c.trips])}];
      for (let k = 0; k < 5; k++)
        series.push({name: `class ${k + 1} allows`, dash: true, color: colors[k],
          points: cells.filter((c) => c.classes[k].allowance !== null).map((c) => [c.curve_deg, c.classes[k].allowance])});
      const used = series.filter((s) => s.points.length);
      plot(box, {title: `${name}: the car's limit and the classes' allowances`, x: 'curvature, deg', y: name + ', in', series: used});
    });
    const plots = [...document.querySelectorAll('svg.plot')];
    const empty = plots.filter((p) => !p.querySelector('.datum')).length;
    document.body.setAttribute('data-plots', String(plots.length));
    document.body.setAttribute('data-empty-plots', String(empty));
    document.body.setAttribute('data-errors', String(errors.length));
    document.body.setAttribute('data-status', errors.length === 0 && empty === 0 && plots.length > 0 ? 'ok' : 'bad');
  }
  try { main(); } catch (e) { document.body.setAttribute('data-status', 'error: ' + e.message); throw e; }
})();
)SIMCARJS";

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
  std::string payload = e.dump();
  // keep the embedded JSON from closing its script element
  for (std::size_t p = 0; (p = payload.find("</", p)) != std::string::npos; p += 3) payload.replace(p, 2, "<\\/");
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>simcar envelope: "
       << esc(sc.value("name", "")) << "</title><style>"
       << "body{font-family:sans-serif;margin:1.5em;max-width:1500px}table{border-collapse:collapse;margin:1em 0}"
       << "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:left;vertical-align:top}"
       << "td.keeps{background:#e6f4e6}td.does_not_keep{background:#f8dede}td.undecided{background:#fff3d6}"
       << "td.no_speed,td.not_applicable{color:#777}svg.plot{margin:4px;border:1px solid #eee}"
       << ".title{font-size:12px;font-weight:bold}.tick{font-size:10px;fill:#555}.label{font-size:11px}"
       << ".legend{font-size:10px}.frame{fill:none;stroke:#999}</style></head><body>\n"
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
       << tables.str() << "\n<script>window.SIMCAR_ENVELOPE=" << payload << ";</script>\n<script>" << kEnvelopePageJs
       << "</script>\n</body></html>\n";
  return html.str();
}

}  // namespace simcar
