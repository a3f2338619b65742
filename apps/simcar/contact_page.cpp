// The contact page: see contact_page.hpp.
#include "contact_page.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "html.hpp"
#include "simcar/core/units.hpp"
#include "simcar/version.hpp"

namespace simcar {

std::string contact_page_html(const contact::ContactTable& t, const std::string& wheel_file,
                              const std::string& rail_file) {
  const std::string wheel = std::filesystem::path(wheel_file).filename().string();
  const std::string rail = std::filesystem::path(rail_file).filename().string();
  using contact::left;
  using contact::right;
  nlohmann::json rows = nlohmann::json::object();
  for (const char* k : {"y", "delta_r", "angle_left", "angle_right", "roll", "wheel_y_left", "wheel_y_right"})
    rows[k] = nlohmann::json::array();
  for (const contact::ContactRow& r : t.rows()) {
    const contact::ContactPoint& l = primary(r, left);
    const contact::ContactPoint& rr = primary(r, right);
    rows["y"].push_back(r.axle_y);
    rows["delta_r"].push_back(l.radius - rr.radius);
    rows["angle_left"].push_back(units::rad_to_deg(l.angle));
    rows["angle_right"].push_back(units::rad_to_deg(rr.angle));
    rows["roll"].push_back(1e3 * r.roll);
    rows["wheel_y_left"].push_back(l.wheel_y);
    rows["wheel_y_right"].push_back(rr.wheel_y);
  }
  const contact::ContactSetup& s = t.setup();
  const bool flange = std::isfinite(t.flange_contact_y());
  nlohmann::json data = {{"rows", rows}, {"flange_contact_y", flange ? nlohmann::json(t.flange_contact_y()) : nullptr}};
  const std::string payload = script_safe(data.dump());
  std::ostringstream h;
  h.precision(4);
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>simcar contact table: "
    << html_escape(wheel) << " on " << html_escape(rail) << "</title><style>"
    << "body{font-family:sans-serif;margin:1.5em;max-width:1500px}" << plot_style() << "</style></head><body>\n"
    << "<h1>simcar contact table: " << html_escape(wheel) << " on " << html_escape(rail) << "</h1>\n<p>simcar "
    << version_string() << ". Gauge " << s.gauge_in << " in (measured " << s.gauge_depth_in
    << " in below the top of rail), rail cant " << s.rail_cant << ", back-to-back " << s.back_to_back_in
    << " in, wheel radius " << s.wheel_radius_in << " in at the tape line. The rigid wheelset shifted laterally by y "
    << "(+ toward the left rail), " << t.rows().size() << " rows; "
    << (flange ? "the flange first touches at y = " : "the flange does not touch within the table's reach, up to y = ")
    << (flange ? t.flange_contact_y() : t.rows().back().axle_y) << " in, and the wheel's steepest angle is "
    << units::rad_to_deg(t.flange_max_angle()) << " deg. Each wheel's primary contact (where the gap is smallest); the columns of contact.csv give every "
       "slot and the Hertz constants.</p>\n<div id=\"plots\"></div>\n<script>window.SIMCAR_CONTACT="
    << payload << ";</script>\n" << page_scripts_html(page_scripts::kContactPageJs) << "</body></html>\n";
  return h.str();
}

}  // namespace simcar
