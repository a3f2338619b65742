#pragma once
// What the command's HTML pages (report.cpp, envelope_page.cpp) share.
#include <string>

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

}  // namespace simcar
