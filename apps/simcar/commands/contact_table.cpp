// simcar contact-table: the contact geometry of two profiles (contact/geometry.hpp); DIR/contact.csv
// and its plots, DIR/contact.html (contact_page.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "../cli.hpp"
#include "../contact_page.hpp"
#include "simcar/simcar.hpp"

namespace simcar::cli {
namespace {

struct ContactArgs {
  std::string wheel, rail, out, gauge, cant;
};

int contact_table(const ContactArgs& a) {
  contact::ContactSetup setup;
  if (!a.gauge.empty()) {
    setup.gauge_in = parse_number(a.gauge, "--gauge");
    require_in_range("--gauge", setup.gauge_in, 54.0, 60.0, "in");
  }
  if (!a.cant.empty()) {  // 1:N, or 0 for upright rails
    const std::string& v = a.cant;
    const auto colon = v.find(':');
    char* end = nullptr;
    const double n =
        colon == std::string::npos ? std::strtod(v.c_str(), &end) : std::strtod(v.c_str() + colon + 1, &end);
    const bool upright = colon == std::string::npos && n == 0.0;
    if (*end != '\0' ||
        !(upright || (colon != std::string::npos && v.substr(0, colon) == "1" && n >= 10.0 && n <= 1000.0)))
      throw InputError("--cant", "'" + v.substr(0, 40) + "' is not 1:N (N from 10 to 1000) or 0");
    setup.rail_cant = upright ? 0.0 : 1.0 / n;
  }
  if (a.wheel.empty() || a.rail.empty())
    throw InputError("--wheel/--rail", "both profiles are needed (examples/profiles/)");
  const contact::ContactTable t =
      contact::build_contact_table(contact::load_profile(a.wheel, contact::ProfileKind::wheel),
                                   contact::load_profile(a.rail, contact::ProfileKind::rail), setup);
  const std::string csv = contact::contact_table_csv(t);
  std::printf("simcar %s: contact geometry of %s on %s, gauge %g in, cant %g\n", version_string(), a.wheel.c_str(),
              a.rail.c_str(), setup.gauge_in, setup.rail_cant);
  if (std::isfinite(t.flange_contact_y()))
    std::printf("  flange contact at a shift of %.4f in, flange angle %.1f deg\n", t.flange_contact_y(),
                units::rad_to_deg(t.flange_max_angle()));
  else  // a flangeless wheel, or a gauge wider than the table reaches
    std::printf("  no flange contact within the table's reach (shifts up to %.4f in), steepest wheel angle %.1f deg\n",
                t.rows().back().axle_y, units::rad_to_deg(t.flange_max_angle()));
  if (!a.out.empty()) {
    write_output(a.out, "contact.csv", csv);
    write_output(a.out, "contact.html", contact_page_html(t, a.wheel, a.rail));
  }
  return 0;
}

}  // namespace

Action add_contact_table(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "contact-table",
      "The contact geometry of a wheelset on two rails from their profiles (docs/contact.md); DIR/contact.csv and "
      "its plots, DIR/contact.html.");
  auto a = std::make_shared<ContactArgs>();
  add_value(*app, "--wheel", a->wheel, "W.csv", "the wheel profile (needed; examples/profiles/)");
  add_value(*app, "--rail", a->rail, "R.csv", "the rail profile (needed)");
  add_value(*app, "--gauge", a->gauge, "G", "the track gauge, 54-60 in");
  add_value(*app, "--cant", a->cant, "1:N|0", "the rail cant, 1:N (N 10-1000) or 0 for upright rails");
  add_value(*app, "--out", a->out, "DIR", "write DIR/contact.csv and DIR/contact.html");
  return [a] { return contact_table(*a); };
}

}  // namespace simcar::cli
