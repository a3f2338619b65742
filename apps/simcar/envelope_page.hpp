#pragma once
/// \file envelope_page.hpp
/// The page of an envelope (simcar envelope): DIR/envelope.html, one self-contained page
/// (inline data, Chart.js and the shared plotting of plot.js inlined, no network). Per variable:
/// the limit against curvature with each class's allowance drawn as a dashed line (zoom, read-out,
/// CSV export), and the table of verdicts.
/// Layout only: every number is the library's (run/envelope.hpp).

#include <string>

namespace simcar {

/// The page's HTML for the text of an envelope.json (envelope_json_text).
std::string envelope_page_html(const std::string& envelope_json);

}  // namespace simcar
