#pragma once
// What the command's HTML pages (report.cpp, envelope_page.cpp, contact_page.cpp) share: the escapes, the plots'
// style and the scripts (Chart.js, plot.js and the page's own, embedded by the build:
// apps/simcar/embed_scripts.cmake).
#include <string>

#include "page_scripts.hpp"  // generated

namespace simcar {

/// Text made safe inside HTML: <, > and & escaped.
inline std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

/// JSON text made safe inside a <script> element: every "</" written "<\/" (the same JSON),
/// so that no string in it can close the element.
inline std::string script_safe(std::string json) {
  for (std::size_t p = 0; (p = json.find("</", p)) != std::string::npos; p += 3) json.replace(p, 2, "<\\/");
  return json;
}

/// The CSS of the plots that plot.js draws (full width, the title and tool bar above the data).
inline const char* plot_style() {
  return ".plot{margin:12px 0 18px;border:1px solid #e3e3e3;padding:6px 8px}"
         ".plot-title{font-size:14px;font-weight:bold;margin:2px 0 4px}"
         ".plot-bar{font-size:12px;margin-bottom:2px}.plot-bar button,.plot-bar select{font-size:12px;margin-right:4px}"
         ".plot-hint{color:#666;margin-left:6px}.plot-empty{color:#b00;padding:1em}"
         ".plot-canvas{position:relative;width:100%;height:360px}"
         ".zoom-band{position:absolute;display:none;background:rgba(31,119,180,.15);border:1px solid "
         "rgba(31,119,180,.5);pointer-events:none}";
}

/// The scripts of a page: Chart.js, the shared plotting (plot.js), then the page's own.
inline std::string page_scripts_html(const char* const* page_js) {
  return "<script>" + page_scripts::text(page_scripts::kChartJs) + "</script>\n<script>" +
         page_scripts::text(page_scripts::kPlotJs) + "</script>\n<script>" + page_scripts::text(page_js) +
         "</script>\n";
}

}  // namespace simcar
