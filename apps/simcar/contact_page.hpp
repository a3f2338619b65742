#pragma once
/// \file contact_page.hpp
/// The page of a contact table (simcar contact-table): DIR/contact.html, one self-contained page
/// (inline data, Chart.js and the shared plotting of plot.js inlined, no network): against the
/// wheelset's lateral shift, the rolling-radius difference, both contact angles, the wheelset's
/// roll, and where each wheel's contact lies on its tread or flange (zoom, read-out, CSV export).
/// Layout only: every number is the library's (contact/geometry.hpp), the rows of contact.csv.

#include <string>

#include "simcar/contact/geometry.hpp"

namespace simcar {

/// The page's HTML; `wheel_file` and `rail_file` are the profiles' files (their names head the page).
std::string contact_page_html(const contact::ContactTable& table, const std::string& wheel_file,
                              const std::string& rail_file);

}  // namespace simcar
