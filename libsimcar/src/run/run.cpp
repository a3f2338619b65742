// One scenario end to end: see simcar/run/run.hpp.
#include "simcar/run/run.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "simcar/core/error.hpp"
#include "simcar/io/files.hpp"
#include "simcar/integrate/steady.hpp"
#include "simcar/output/channels.hpp"
#include "simcar/output/criteria.hpp"
#include "simcar/core/units.hpp"

namespace simcar {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// appends v in the shortest form that reads back to the same double
void append_number(std::string& line, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  line.append(buf, r.ptr);
}

struct Peak {
  double max = -std::numeric_limits<double>::infinity(), min = std::numeric_limits<double>::infinity(), max_at_ft = 0,
         min_at_ft = 0;
};

}  // namespace

Prepared::Prepared(const Scenario& s)
    : wheel_rail(resolved_wheel_rail(s)),
      geometry(track_spec(s, s.vehicle)),
      car(track::CarGeometry::of(s.vehicle, wheel_rail, geometry.spec())),
      speed(units::mph_to_in_s(s.speed_mph)),
      model(model::make_model(modelled_vehicle(s), wheel_rail, speed, car.nominal_semi_clearance)) {}

std::vector<int> channels_from_names(const std::string& list) {
  std::vector<int> out;
  if (list == "all") return out;
  std::stringstream ss(list);
  const auto& table = output::channel_table();
  for (std::string name; std::getline(ss, name, ',');) {
    int found = -1;
    for (int k = 0; k < output::kChannels; ++k)
      if (name == table[static_cast<std::size_t>(k)].name) found = k;
    if (found < 0)
      throw InputError("--channels", "'" + name.substr(0, 80) + "' is not a channel name (docs/vehicle.md lists them)");
    out.push_back(found);
  }
  if (out.empty()) throw InputError("--channels", "no channel named");
  return out;
}

double projected_output_bytes(const Scenario& s, const RunOptions& options) {
  const Prepared p(s);
  const double car_length = 2.0 * (s.vehicle.half_wheelbase + s.vehicle.truck_semi_spacing);
  const double length_in = p.geometry.length() + (s.run_out_ft ? units::ft_to_in(*s.run_out_ft) : car_length);
  const double rows = options.output_interval_ft > 0.0 ? units::in_to_ft(length_in) / options.output_interval_ft
                                                       : length_in / p.speed / options.output_interval_s;
  const double columns = 2.0 + (options.channels.empty() ? output::kChannels : options.channels.size());
  return rows * columns * 11.0;
}

VehicleParams modelled_vehicle(const Scenario& s) {
  VehicleParams vp = s.vehicle;
  // Readings::body_roll_inertia "centerplate" (App. C.3 listing, HXCINV): the roll inertia
  // about the centre plate, H_T below the centre of gravity (parallel axes)
  if (s.readings.body_roll_inertia == "centerplate")
    vp.body_roll_inertia += vp.body_mass * vp.cg_height_above_centerplate * vp.cg_height_above_centerplate;
  return vp;
}

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  result.scenario = s;
  const VehicleParams& vp = s.vehicle;
  const Prepared prepared(s);
  const track::Geometry& geometry = prepared.geometry;
  const model::Model& m = prepared.model;
  integrate::Course course = prepared.course();
  course.start = options.start_in;
  integrate::Settings settings;
  settings.method = integrate::integrator_from_string(s.integrator);
  settings.dt = s.dt_s;
  settings.tolerance = s.tolerance;
  // the adaptive step's observations at every row time (also without a file: the same peaks)
  settings.output_interval = options.output_interval_ft > 0.0
                                  ? units::ft_to_in(options.output_interval_ft) / prepared.speed
                                  : options.output_interval_s;
  settings.relative_tolerance = s.full_relative_tolerance;
  settings.absolute_tolerance = s.full_absolute_tolerance;
  const double car_length = 2.0 * (vp.half_wheelbase + vp.truck_semi_spacing);
  const double run_out = s.run_out_ft ? units::ft_to_in(*s.run_out_ft) : car_length;
  if (!(options.start_in >= 0.0 && options.start_in < geometry.length() + run_out))
    throw InputError("start_in", "value " + detail::format_number(options.start_in) +
                                     " in must lie on the track, before its end");
  const double duration = (geometry.length() + run_out - options.start_in) / prepared.speed;

  // §5.2.1: start from the steady curving state at the start of the track (or, continuing, from
  // the state given)
  integrate::SteadyState steady;
  if (options.initial_state) steady.x = *options.initial_state;
  else steady = integrate::solve_steady(m, prepared.start_inputs());

  const auto& table = output::channel_table();
  std::unique_ptr<io::AtomicFile> csv;
  if (!options.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec) throw OutputError(options.out_dir + ": cannot create the output folder (" + ec.message() + ")");
    csv = std::make_unique<io::AtomicFile>((fs::path(options.out_dir) / "timeseries.csv").string());
    auto& o = csv->stream();
    o << "time_s,distance_ft";
    if (options.channels.empty())
      for (const auto& c : table) o << ',' << c.name;
    for (int k : options.channels) {
      if (k < 0 || k >= output::kChannels)
        throw InputError("channels", "index " + std::to_string(k) + " is not a channel (0-" +
                                         std::to_string(output::kChannels - 1) + ")");
      o << ',' << table[static_cast<std::size_t>(k)].name;
    }
    o << '\n';
  }
  if (!(options.output_interval_s > 0.0) || !(options.output_interval_ft >= 0.0))
    throw InputError("output_interval", "the row interval must be > 0 s (or >= 0 ft)");
  std::array<Peak, output::kChannels> peaks;
  output::MeasureTracker measures;
  // today's criteria (output/criteria.hpp), with the run's flange angle and friction in Nadal's limit
  output::CriteriaSettings criteria_settings;
  output::set_wheel_rail(criteria_settings, prepared.wheel_rail.flange_angle_deg, prepared.wheel_rail.friction);
  output::CriteriaTracker criteria(criteria_settings);
  output::CriteriaInput ci;
  ci.static_wheel_load = m.derived.static_wheel_load;
  output::Channels ch{};
  double next_row = 0.0;
  std::string row;
  const auto observe = [&](const integrate::Sample& smp) {
    output::compute_channels(m, smp, ch);
    measures.observe(smp);
    ci.time_s = smp.time;
    ci.distance_in = smp.distance;
    for (int i = 0; i < 4; ++i) {
      const auto& w = smp.data.wheelset[i];
      ci.axle[i] = {{w.force_left, smp.data.load_left[i / 2]},
                    {w.force_right, smp.data.load_right[i / 2]},
                    smp.data.local[model::axle_yaw_connection(i)]};
    }
    criteria.observe(ci);
    result.final_state = smp.state;
    const double at_ft = units::in_to_ft(smp.distance);
    for (int k = 0; k < output::kChannels; ++k) {
      if (!std::isfinite(ch[k]))
        throw NumericalError("at t = " + detail::format_number(smp.time) + " s: channel " + table[k].name +
                             " is not finite");
      if (ch[k] > peaks[k].max) peaks[k].max = ch[k], peaks[k].max_at_ft = at_ft;
      if (ch[k] < peaks[k].min) peaks[k].min = ch[k], peaks[k].min_at_ft = at_ft;
    }
    // rows every output_interval_s of time, or every output_interval_ft of track
    const double at = options.output_interval_ft > 0.0 ? at_ft : smp.time;
    if (csv && at >= next_row - 1e-9) {
      row.clear();
      append_number(row, smp.time);
      row += ',';
      append_number(row, at_ft);
      if (options.channels.empty())
        for (double x : ch) {
          row += ',';
          append_number(row, x);
        }
      for (int k : options.channels) {
        row += ',';
        append_number(row, ch[static_cast<std::size_t>(k)]);
      }
      row += '\n';
      csv->stream() << row;
      csv->check();  // a full disk stops the run when it happens
      const double step = options.output_interval_ft > 0.0 ? options.output_interval_ft : options.output_interval_s;
      next_row = next_row + step > at ? next_row + step : at + step;
    }
  };
  result.stats = integrate::simulate(m, course, settings, duration, steady.x, observe);
  result.measures = measures.measures();
  result.peak_axle1_left_force_lbf = peaks[32].max;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  json summary;
  summary["scenario"] = json::parse(to_json_string(s));
  summary["integrator"] = s.integrator;
  summary["dt_s"] = s.dt_s;
  summary["simulated_time_s"] = result.stats.simulated_time;
  summary["wall_time_s"] = result.wall_time_s;
  summary["steps"] = result.stats.steps;
  summary["evaluations"] = result.stats.evaluations;
  summary["jacobians"] = result.stats.jacobians;
  summary["fallback_steps"] = result.stats.fallback_steps;
  summary["track_length_ft"] = units::in_to_ft(geometry.length());
  summary["superelevation_in"] = geometry.spec().superelevation;
  summary["steady_state"] = {{"iterations", steady.iterations}, {"residual", steady.residual}};
  const integrate::Derailment& dr = result.stats.derailment;
  summary["derailed"] = dr.occurred ? json{{"at_ft", units::in_to_ft(dr.distance)},
                                           {"at_s", dr.time},
                                           {"axle", dr.axle},
                                           {"wheel", dr.left ? "left" : "right"},
                                           {"overlap_in", dr.overlap}}
                                    : json(nullptr);
  json jm = json::object();
  for (const auto& me : result.measures) {
    json e = {{"value", me.peak},     {"unit", me.unit},           {"at_ft", me.peak_at_ft},
              {"at_s", me.peak_at_s}, {"threshold", me.threshold}, {"crossed", me.crossed},
              {"direction", me.larger_is_worse ? "max" : "min"}, {"marginal", me.marginal()}};
    if (me.peak_axle > 0) e["axle"] = me.peak_axle;
    e["first_crossed_at_ft"] = me.crossed ? json(me.first_crossed_at_ft) : json(nullptr);
    jm[me.name] = e;
  }
  summary["measures"] = jm;
  json jc = json::object();
  const auto results = criteria.results();
  const auto where = [](const output::Where& w) {
    json e = {{"at_ft", w.at_ft}, {"at_s", w.at_s}, {"axle", w.axle}};
    if (w.side != 0) e["wheel"] = w.side > 0 ? "left" : "right";
    return e;
  };
  const auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (int k = 0; k < output::kCriteria; ++k) {
    const auto& info = output::criteria_table()[static_cast<std::size_t>(k)];
    const auto& r = results[static_cast<std::size_t>(k)];
    jc[info.name] = {{"value", number(r.peak)},      {"unit", info.unit},
                     {"direction", info.direction},  {"threshold", r.threshold},
                     {"where", where(r.peak_at)},    {"longest_excursion_s", r.longest_s},
                     {"longest_excursion_ft", r.longest_ft}, {"tripped", r.tripped},
                     {"first_tripped", r.tripped ? where(r.tripped_at) : json(nullptr)}};
  }
  summary["criteria"] = jc;
  json jp = json::object();
  for (int k = 0; k < output::kChannels; ++k)
    jp[table[k].name] = {{"max", peaks[k].max},
                         {"max_at_ft", peaks[k].max_at_ft},
                         {"min", peaks[k].min},
                         {"min_at_ft", peaks[k].min_at_ft},
                         {"unit", table[k].unit}};
  summary["peaks"] = jp;
  result.summary_json = summary.dump(2);
  if (csv) {
    io::AtomicFile sj((fs::path(options.out_dir) / "summary.json").string());
    sj.stream() << result.summary_json << '\n';
    // both files written and synced before either is renamed: a run's results appear together
    csv->close();
    sj.close();
    csv->commit();
    sj.commit();
  }
  return result;
}

}  // namespace simcar
