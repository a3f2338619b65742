// Scenario JSON: see simcar/scenario/scenario.hpp.
#include "simcar/scenario/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "simcar/core/error.hpp"
#include "simcar/io/json.hpp"
#include "simcar/params/vehicle_file.hpp"
#include "simcar/track/inputs.hpp"
#include "simcar/core/units.hpp"

namespace simcar {

using nlohmann::json;

namespace {

// --- writing ---------------------------------------------------------------------------------

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json segment_json(const track::Segment& g) {
  return {{"length_ft", units::in_to_ft(g.length)},  {"cusp_left_in", g.cusp_left},
          {"cusp_right_in", g.cusp_right},           {"low_joint_left_in", g.low_joint_left},
          {"low_joint_right_in", g.low_joint_right}, {"sine_double_amplitude_in", g.sine_double_amplitude}};
}

json to_json(const Scenario& s) {
  json vehicle = json::object();
  VehicleParams vp = s.vehicle;
  visit_fields(vp, [&](const char* name, double& v, const char*, double, double) { vehicle[name] = v; });
  json wr = {{"profile", s.wheel_rail_profile}, {"cone_angle", optional_number(s.cone_angle)}};
  WheelRailParams wp = s.wheel_rail;
  visit_fields(wp, [&](const char* name, double& v, const char*, double, double) {
    if (std::string(name) != "cone_angle") wr[name] = v;
  });
  const TrackScenario& t = s.track;
  json segments = json::array();
  for (const auto& g : t.segments) segments.push_back(segment_json(g));
  json track = {{"curve_deg", t.curve_deg},
                {"curve_direction", t.curve_direction},
                {"balance_speed_mph", optional_number(t.balance_speed_mph)},
                {"superelevation_in", optional_number(t.superelevation_in)},
                {"elevation_base_in", t.elevation_base_in},
                {"gauge_min_in", t.gauge_min_in},
                {"gauge_max_in", t.gauge_max_in},
                {"crosslevel_cusp_in", t.crosslevel_cusp_in},
                {"sine_wavelength_ft", t.sine_wavelength_ft},
                {"sine_double_amplitude_in", t.sine_double_amplitude_in},
                {"rail_length_ft", t.rail_length_ft},
                {"joints", t.joints},
                {"lateral_joint_length_in", t.lateral_joint_length_in},
                {"vertical_joint_length_in", optional_number(t.vertical_joint_length_in)},
                {"lead_in_rail_lengths", t.lead_in_rail_lengths},
                {"perturbed_rail_lengths", t.perturbed_rail_lengths},
                {"curve_start_ft", optional_number(t.curve_start_ft)},
                {"spiral_in_ft", t.spiral_in_ft},
                {"curve_length_ft", optional_number(t.curve_length_ft)},
                {"spiral_out_ft", t.spiral_out_ft},
                {"geometry_file", t.geometry_file},
                {"random", t.random ? json{{"fra_class", t.random->fra_class},
                                           {"seed", t.random->seed},
                                           {"length_ft", t.random->length_ft},
                                           {"scale", t.random->scale}}
                                    : json(nullptr)},
                {"segments", segments}};
  return {{"name", s.name},
          {"description", s.description},
          {"speed_mph", s.speed_mph},
          {"vehicle", vehicle},
          {"wheel_rail", wr},
          {"track", track},
          {"readings", json{{"body_roll_inertia", s.readings.body_roll_inertia}}},
          {"integrator", s.integrator},
          {"dt_s", s.dt_s},
          {"tolerance", s.tolerance},
          {"full_relative_tolerance", s.full_relative_tolerance},
          {"full_absolute_tolerance", s.full_absolute_tolerance},
          {"run_out_ft", optional_number(s.run_out_ft)}};
}

// --- reading ---------------------------------------------------------------------------------

struct Reader {
  std::string source;
  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    throw InputError(path, msg + " (in " + source + ")");
  }
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(path, "missing");
    return *it;
  }
  double number(const json& j, const std::string& path, double lo, double hi, const std::string& unit) const {
    if (!j.is_number()) fail(path, "expected a number, got " + io::brief(j));
    const double v = j.get<double>();
    try {
      require_in_range(path, v, lo, hi, unit);
    } catch (const InputError& e) {
      fail(path, std::string(e.what()).substr(path.size() + 2));
    }
    return v;
  }
  std::optional<double> optional(const json& j, const std::string& path, double lo, double hi,
                                 const std::string& unit) const {
    if (j.is_null()) return std::nullopt;
    return number(j, path, lo, hi, unit);
  }
  int integer(const json& j, const std::string& path, int lo, int hi) const {
    if (!j.is_number_integer()) fail(path, "expected a whole number, got " + io::brief(j));
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      fail(path, "value " + io::brief(j) + " is outside the allowed range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    const auto v = j.get<long long>();
    if (v < lo || v > hi)
      fail(path, "value " + std::to_string(v) + " is outside the allowed range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    return static_cast<int>(v);
  }
  std::string choice(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    if (!j.is_string()) fail(path, "expected one of " + list + ", got " + io::brief(j));
    const std::string v = j.get<std::string>();
    for (const char* a : allowed)
      if (v == a) return v;
    fail(path, "'" + v + "' is not one of " + list);
  }
  std::string text(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, got " + io::brief(j));
    return j.get<std::string>();
  }
};

// overlays `src` on `dst` (the defaults): every key of src must exist in dst
void overlay(json& dst, const json& src, const std::string& path, const Reader& r) {
  if (!src.is_object()) r.fail(path.empty() ? "(document)" : path, "expected an object, got " + io::brief(src));
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string p = path.empty() ? it.key() : path + "." + it.key();
    const auto d = dst.find(it.key());
    if (d == dst.end()) r.fail(p, "unknown key");
    if (d->is_object()) {
      overlay(*d, *it, p, r);
    } else {
      *d = *it;
    }
  }
}

void apply_set(json& doc, const std::string& assignment, const Reader& r) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "'" + assignment + "' is not of the form dotted.path=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  json* node = &doc;
  std::stringstream parts(path);
  std::string key, walked;
  while (std::getline(parts, key, '.')) {
    walked += (walked.empty() ? "" : ".") + key;
    if (!node->is_object() || node->find(key) == node->end())
      throw InputError(path, "unknown scenario path (no field '" + walked + "')");
    node = &(*node)[key];
  }
  if (node->is_object()) throw InputError(path, "is a group of fields; set one of its members");
  json value;
  try {
    value = json::parse(text);
  } catch (const json::exception&) {
    value = text;  // a bare word is a string
  }
  try {
    (void)value.dump();  // a string that is not UTF-8 cannot be stored
  } catch (const json::exception&) {
    throw InputError("--set " + path, "the value is not valid UTF-8 text");
  }
  (void)r;
  *node = value;
}

track::Segment read_segment(const json& j, const std::string& p, const Reader& r) {
  if (!j.is_object()) r.fail(p, "expected an object");
  static const char* keys[] = {"length_ft",         "cusp_left_in",       "cusp_right_in",
                               "low_joint_left_in", "low_joint_right_in", "sine_double_amplitude_in"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) r.fail(p + "." + it.key(), "unknown key");
  }
  const auto get = [&](const char* k, double lo, double hi, const char* unit) {
    return j.contains(k) ? r.number(j.at(k), p + "." + k, lo, hi, unit) : 0.0;
  };
  track::Segment g;
  g.length = units::ft_to_in(r.number(r.at(j, "length_ft", p + ".length_ft"), p + ".length_ft", 1e-3, 1e6, "ft"));
  g.cusp_left = get("cusp_left_in", -6.0, 6.0, "in");
  g.cusp_right = get("cusp_right_in", -6.0, 6.0, "in");
  g.low_joint_left = get("low_joint_left_in", -3.0, 3.0, "in");
  g.low_joint_right = get("low_joint_right_in", -3.0, 3.0, "in");
  g.sine_double_amplitude = get("sine_double_amplitude_in", 0.0, 12.0, "in");
  return g;
}

Scenario from_json(const json& j, const Reader& r) {
  Scenario s;
  s.name = r.text(r.at(j, "name", "name"), "name");
  s.description = r.text(r.at(j, "description", "description"), "description");
  s.speed_mph = r.number(r.at(j, "speed_mph", "speed_mph"), "speed_mph", 0.1, 150.0, "mph");
  const json& v = j.at("vehicle");
  visit_fields(s.vehicle, [&](const char* name, double& field, const char* unit, double lo, double hi) {
    field = r.number(v.at(name), std::string("vehicle.") + name, lo, hi, unit);
  });
  const json& w = j.at("wheel_rail");
  s.wheel_rail_profile =
      r.choice(w.at("profile"), "wheel_rail.profile", {"new", "worn_wide_gauge", "worn_standard_gauge"});
  s.cone_angle = r.optional(w.at("cone_angle"), "wheel_rail.cone_angle", 0.0, 0.5, "rad");
  visit_fields(s.wheel_rail, [&](const char* name, double& field, const char* unit, double lo, double hi) {
    if (std::string(name) != "cone_angle")
      field = r.number(w.at(name), std::string("wheel_rail.") + name, lo, hi, unit);
  });
  const json& t = j.at("track");
  TrackScenario& ts = s.track;
  ts.curve_deg = r.number(t.at("curve_deg"), "track.curve_deg", 0.0, 30.0, "deg");
  ts.curve_direction = r.choice(t.at("curve_direction"), "track.curve_direction", {"right", "left"});
  ts.balance_speed_mph = r.optional(t.at("balance_speed_mph"), "track.balance_speed_mph", 0.0, 150.0, "mph");
  ts.superelevation_in = r.optional(t.at("superelevation_in"), "track.superelevation_in", -10.0, 10.0, "in");
  if (!ts.balance_speed_mph && !ts.superelevation_in)
    r.fail("track.superelevation_in", "give track.superelevation_in or track.balance_speed_mph (both are null)");
  ts.elevation_base_in = r.number(t.at("elevation_base_in"), "track.elevation_base_in", 40.0, 80.0, "in");
  ts.gauge_min_in = r.number(t.at("gauge_min_in"), "track.gauge_min_in", 54.0, 60.0, "in");
  ts.gauge_max_in = r.number(t.at("gauge_max_in"), "track.gauge_max_in", ts.gauge_min_in, 60.0, "in");
  {  // App. B.3.7: CR = CR_ref + (gauge - gauge_ref) / 2 must leave the wheelset some play
    const double cr = s.wheel_rail.semi_clearance(ts.gauge_min_in);
    if (!(cr > 0.0))
      r.fail("track.gauge_min_in", "value " + detail::format_number(ts.gauge_min_in) +
                                       " in leaves the wheelset no lateral play (semi-clearance " +
                                       detail::format_number(cr) + " in); the wheel/rail pair needs a gauge above " +
                                       detail::format_number(s.wheel_rail.reference_gauge -
                                                             2.0 * s.wheel_rail.semi_clearance_at_reference_gauge) +
                                       " in");
  }
  ts.crosslevel_cusp_in = r.number(t.at("crosslevel_cusp_in"), "track.crosslevel_cusp_in", 0.0, 3.0, "in");
  ts.sine_wavelength_ft = r.number(t.at("sine_wavelength_ft"), "track.sine_wavelength_ft", 1.0, 1000.0, "ft");
  ts.sine_double_amplitude_in =
      r.number(t.at("sine_double_amplitude_in"), "track.sine_double_amplitude_in", 0.0, 12.0, "in");
  ts.rail_length_ft = r.number(t.at("rail_length_ft"), "track.rail_length_ft", 1.0, 400.0, "ft");
  ts.joints = r.choice(t.at("joints"), "track.joints", {"staggered", "symmetric"});
  ts.lateral_joint_length_in =
      r.number(t.at("lateral_joint_length_in"), "track.lateral_joint_length_in", 1.0, 1e4, "in");
  ts.vertical_joint_length_in =
      r.optional(t.at("vertical_joint_length_in"), "track.vertical_joint_length_in", 1.0, 1e4, "in");
  ts.lead_in_rail_lengths = r.integer(t.at("lead_in_rail_lengths"), "track.lead_in_rail_lengths", 0, 1000);
  ts.perturbed_rail_lengths = r.integer(t.at("perturbed_rail_lengths"), "track.perturbed_rail_lengths", 0, 100000);
  ts.curve_start_ft = r.optional(t.at("curve_start_ft"), "track.curve_start_ft", 0.0, 1e7, "ft");
  ts.spiral_in_ft = r.number(t.at("spiral_in_ft"), "track.spiral_in_ft", 0.0, 1e5, "ft");
  ts.curve_length_ft = r.optional(t.at("curve_length_ft"), "track.curve_length_ft", 0.0, 1e7, "ft");
  ts.spiral_out_ft = r.number(t.at("spiral_out_ft"), "track.spiral_out_ft", 0.0, 1e5, "ft");
  ts.geometry_file = r.text(t.at("geometry_file"), "track.geometry_file");
  if (!t.at("random").is_null()) {
    const json& rj = t.at("random");
    if (!rj.is_object()) r.fail("track.random", "expected an object {fra_class, seed, length_ft, scale} or null");
    for (auto it = rj.begin(); it != rj.end(); ++it)
      if (it.key() != "fra_class" && it.key() != "seed" && it.key() != "length_ft" && it.key() != "scale")
        r.fail("track.random." + it.key(), "unknown key (fra_class, seed, length_ft, scale)");
    track::RandomSpec rs;
    if (rj.contains("fra_class")) rs.fra_class = r.integer(rj.at("fra_class"), "track.random.fra_class", 1, 6);
    if (rj.contains("seed")) {
      if (!rj.at("seed").is_number_unsigned()) r.fail("track.random.seed", "expected a whole number >= 0");
      rs.seed = rj.at("seed").get<std::uint64_t>();
    }
    if (rj.contains("length_ft")) rs.length_ft = r.number(rj.at("length_ft"), "track.random.length_ft", 1.0, 1e6, "ft");
    if (rj.contains("scale")) rs.scale = r.number(rj.at("scale"), "track.random.scale", 0.0, 10.0, "");
    ts.random = rs;
  }
  const json& segs = t.at("segments");
  if (!segs.is_array()) r.fail("track.segments", "expected an array of segments");
  for (std::size_t i = 0; i < segs.size(); ++i)
    ts.segments.push_back(read_segment(segs[i], "track.segments[" + std::to_string(i) + "]", r));
  s.readings.body_roll_inertia =
      r.choice(j.at("readings").at("body_roll_inertia"), "readings.body_roll_inertia", {"cg", "centerplate"});
  s.integrator = r.choice(j.at("integrator"), "integrator", {"full", "reduced-lagged", "reduced-newton"});
  // 0: the adaptive step (integrate/simulate.hpp)
  const bool adaptive = j.at("dt_s").is_number() && j.at("dt_s").get<double>() == 0.0;
  s.dt_s = adaptive ? 0.0 : r.number(j.at("dt_s"), "dt_s", 1e-6, 0.1, "s");
  s.tolerance = r.number(j.at("tolerance"), "tolerance", 1e-8, 0.1, "");
  s.full_relative_tolerance = r.number(j.at("full_relative_tolerance"), "full_relative_tolerance", 1e-13, 1e-2, "");
  s.full_absolute_tolerance = r.number(j.at("full_absolute_tolerance"), "full_absolute_tolerance", 1e-15, 1e-2, "");
  s.run_out_ft = r.optional(j.at("run_out_ft"), "run_out_ft", 0.0, 1e6, "ft");
  return s;
}

// "vehicle": "FILE" names a vehicle file (params/vehicle_file.hpp), relative to the scenario's
// folder; it stands for every vehicle field
json with_vehicle_file(json user, const std::string& source) {
  if (!user.is_object() || !user.contains("vehicle") || !user.at("vehicle").is_string()) return user;
  const std::string name = user.at("vehicle").get<std::string>();
  if (name.empty()) throw InputError("vehicle", "an empty vehicle file name (in " + source + ")");
  std::filesystem::path file(name);
  if (file.is_relative()) {
    std::error_code ec;
    const bool from_file = std::filesystem::is_regular_file(source, ec);
    file = (from_file ? std::filesystem::path(source).parent_path() : std::filesystem::path(".")) / file;
  }
  user["vehicle"] = json::parse(vehicle_to_json(load_vehicle_file(file.string())));
  return user;
}

// "track.geometry_file": resolved relative to the scenario's folder; the analytic layout it
// replaces may not be given beside it (an error naming both fields)
json with_geometry_file(json user, const std::string& source) {
  if (!user.is_object() || !user.contains("track") || !user.at("track").is_object()) return user;
  json& t = user.at("track");
  if (!t.contains("geometry_file") || !t.at("geometry_file").is_string() ||
      t.at("geometry_file").get<std::string>().empty())
    return user;
  for (const char* k : {"curve_deg", "superelevation_in", "balance_speed_mph", "gauge_max_in", "crosslevel_cusp_in",
                        "sine_double_amplitude_in", "segments", "curve_start_ft", "spiral_in_ft", "curve_length_ft",
                        "spiral_out_ft"})
    if (t.contains(k))
      throw InputError("track.geometry_file", std::string("a geometry file replaces the analytic track, so track.") + k +
                                                  " may not be given beside it (in " + source + ")");
  std::filesystem::path file(t.at("geometry_file").get<std::string>());
  if (file.is_relative()) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(source, ec)) file = std::filesystem::path(source).parent_path() / file;
  }
  t["geometry_file"] = file.string();
  t["curve_deg"] = 0.0;  // the file's design columns give the curve and its cant
  t["superelevation_in"] = 0.0;
  t["balance_speed_mph"] = nullptr;
  t["gauge_max_in"] = t.value("gauge_min_in", TrackScenario{}.gauge_min_in);
  t["lead_in_rail_lengths"] = 0;
  t["perturbed_rail_lengths"] = 0;
  return user;
}

Scenario parse_document(const json& given, const std::string& source, const std::vector<std::string>& sets) {
  const Reader r{source};
  const json user = with_geometry_file(with_vehicle_file(given, source), source);
  json doc = to_json(Scenario{});
  overlay(doc, user, "", r);
  for (const auto& a : sets) apply_set(doc, a, Reader{"--set " + a});
  return from_json(doc, r);
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
  // strict: bounded nesting, no duplicate keys, io::brief messages (io/json.hpp)
  return parse_document(io::parse_json_strict(text, source), source, sets);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& sets) {
  if (path.empty()) return parse_document(json::object(), "(default scenario)", sets);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a scenario file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the scenario file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scenario(buf.str(), path, sets);
}

std::string to_json_string(const Scenario& s, int indent) { return to_json(s).dump(indent); }

WheelRailParams resolved_wheel_rail(const Scenario& s) {
  WheelRailParams w = s.wheel_rail;
  if (s.wheel_rail_profile == "worn_wide_gauge")
    w.cone_angle = WheelRailParams::worn_wide_gauge().cone_angle;
  else if (s.wheel_rail_profile == "worn_standard_gauge")
    w.cone_angle = WheelRailParams::worn_standard_gauge().cone_angle;
  else
    w.cone_angle = WheelRailParams::new_wheels().cone_angle;
  if (s.cone_angle) w.cone_angle = *s.cone_angle;
  return w;
}

track::TrackSpec track_spec(const Scenario& s, const VehicleParams& vp) {
  const TrackScenario& t = s.track;
  track::TrackSpec ts;
  ts.curve_deg = t.curve_deg;
  ts.direction = t.curve_direction == "left" ? track::CurveDirection::left : track::CurveDirection::right;
  ts.elevation_base = t.elevation_base_in;
  ts.superelevation = t.superelevation_in
                          ? *t.superelevation_in
                          : track::balance_superelevation(t.curve_deg, units::mph_to_in_s(*t.balance_speed_mph),
                                                          t.elevation_base_in, vp.gravity);
  ts.gauge = t.gauge_min_in;
  ts.rail_length = units::ft_to_in(t.rail_length_ft);
  ts.staggered = t.joints == "staggered";
  ts.lateral_joint_length = t.lateral_joint_length_in;
  ts.vertical_joint_length = t.vertical_joint_length_in.value_or(t.lateral_joint_length_in);
  ts.sine_wavelength = units::ft_to_in(t.sine_wavelength_ft);
  if (t.curve_start_ft) ts.curve_start = units::ft_to_in(*t.curve_start_ft);
  ts.spiral_in = units::ft_to_in(t.spiral_in_ft);
  if (t.curve_length_ft) ts.curve_length = units::ft_to_in(*t.curve_length_ft);
  ts.spiral_out = units::ft_to_in(t.spiral_out_ft);
  ts.random = t.random;
  if (!t.geometry_file.empty()) {  // the file's design and irregularities replace the analytic track
    ts.geometry_file = t.geometry_file;
    ts.curve_deg = 0.0;
    ts.superelevation = 0.0;
    return ts;
  }
  if (!t.segments.empty()) {
    ts.segments = t.segments;
    return ts;
  }
  // lead-in of steady curve, then the perturbed track: cusps on the outer (high) rail, which
  // is the left rail of a right-hand curve (and of tangent track), low joints on both rails
  track::Segment lead;
  lead.length = t.lead_in_rail_lengths * ts.rail_length;
  track::Segment p;
  p.length = t.perturbed_rail_lengths * ts.rail_length;
  const double cusp = t.gauge_max_in - t.gauge_min_in;
  (ts.direction == track::CurveDirection::left ? p.cusp_right : p.cusp_left) = cusp;
  p.low_joint_left = p.low_joint_right = t.crosslevel_cusp_in;
  p.sine_double_amplitude = t.sine_double_amplitude_in;
  if (lead.length > 0.0) ts.segments.push_back(lead);
  if (p.length > 0.0) ts.segments.push_back(p);
  return ts;
}

}  // namespace simcar
