// simcar: the command-line tool. A thin driver: every number it prints is computed by the
// library. Subcommands:
//   simcar run [SCENARIO.json] [--out DIR] [--integrator NAME] [--dt S] [--set path=value ...]
//                     one run; no scenario: the report's sample run (Figs. 5.2-1 to 5.2-11)
//   simcar defaults   the default scenario, every field, as JSON
//   simcar schema     the scenario's JSON Schema, generated from the loader's field lists
//   simcar channels   the output channels as Markdown (docs/channels.md)
//   simcar parameters the vehicle and wheel/rail parameters as Markdown (docs/parameters.md)
//   simcar check      the component check values of the report (Nadal limits, friction
//                     moments, derived parameters, Table 5.2-1, element breakpoints)
//   simcar --version
//   simcar study STUDY.json --out DIR [--jobs N] [--resume] [--shard K/N | --merge]
//   simcar limit [SCENARIO.json] --vary FIELD --from A --to B --measure NAME [--tol T] [--out DIR]
//   simcar curve [SCENARIO.json] [--curves ...] [--mu ...] [--gauge ...] [--out DIR]
//   simcar envelope [SCENARIO.json] [--speeds A:B:STEP] [--curves ...] [--vars ...] [--criteria ...]
//                     [--tol T] [--jobs N] [--resume] [--out DIR]
// Exit codes: 0 done, 1 unexpected error, 2 bad input (usage, scenario), 3 the run failed
// numerically (no result files are left behind), 4 a study finished with failed runs.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "envelope_page.hpp"
#include "report.hpp"
#include "simcar/io/files.hpp"
#include "simcar/simcar.hpp"

namespace {

using namespace simcar;

int usage(std::FILE* to) {
  std::fprintf(to,
               "usage: simcar <command>\n"
               "  run [SCENARIO.json] [--out DIR] [--integrator full|reduced-lagged|reduced-newton|full-implicit]\n"
               "      [--dt S] [--set dotted.path=value ...] [--output-interval 0.01s|1ft]\n"
               "      [--channels name,name,...] [--format csv|hdf5]\n"
               "              run a scenario (default: the report's sample run), write\n"
               "              DIR/timeseries.csv (or .h5) and DIR/summary.json (DIR default: out)\n"
               "  study STUDY.json --out DIR [--jobs N] [--resume] [--shard K/N | --merge]\n"
               "              run a study (lists, grids, limit searches); DIR/results.csv, results.json;\n"
               "              --shard K/N runs part K of N only, --merge writes the tables of the parts\n"
               "  limit [SCENARIO.json] --vary FIELD --from A --to B --measure NAME [--tol T]\n"
               "      [--set path=value ...] [--out DIR]\n"
               "              the critical value of FIELD for a derailment measure, by bisection\n"
               "  envelope [SCENARIO.json] [--speeds 10:25:5] [--curves 0,5,10,15]\n"
               "      [--vars gauge,crosslevel,alignment,sinusoid,sinusoid:W] [--criteria a,b] [--tol T]\n"
               "      [--set path=value ...] [--jobs N] [--resume] [--out DIR]\n"
               "              per curvature, the largest value of each track variable at which no\n"
               "              criterion trips at any speed, against the 49 CFR 213 classes 1-5;\n"
               "              DIR/envelope.json, envelope.csv, envelope.html (DIR default: out/envelope)\n"
               "  curve [SCENARIO.json] [--curves 3,5,10] [--mu 0.375,0.5] [--gauge 56.5,57.5]\n"
               "      [--set path=value ...] [--out DIR]\n"
               "              steady curving forces per axle, solved as an equilibrium\n"
               "  modes [SCENARIO.json] [--speed-range A:B:STEP] [--rail-length FT] [--set path=value ...]\n"
               "      [--out DIR]\n"
               "              the car's modes (linear model, small-motion slopes and friction slipping)\n"
               "              and the speed at which a rail length excites each; DIR/modes.json\n"
               "  track-check [SCENARIO.json] [--class N] [--set path=value ...] [--out DIR]\n"
               "              the scenario's track against the geometry limits of 49 CFR 213 for\n"
               "              class N (default 2: 10-25 mph); DIR/exceptions.json; exit 0 either way\n"
               "  contact-table --wheel W.csv --rail R.csv [--gauge G] [--cant 1:40] [--out DIR]\n"
               "              the contact geometry of a wheelset on two rails from their profiles\n"
               "              (docs/contact.md); DIR/contact.csv\n"
               "  verdicts DIR EXPECTED.json\n"
               "              compare a study's results with the stated results of an expected file;\n"
               "              exit 5 when a verdict differs from the one the file records\n"
               "  defaults    print the default scenario (every field) as JSON\n"
               "  schema      print the scenario's JSON Schema (docs/scenario.schema.json)\n"
               "  channels    print the output channels as a Markdown table (docs/channels.md)\n"
               "  parameters  print the vehicle and wheel/rail parameters as Markdown (docs/parameters.md)\n"
               "  check       print the component check values of the 1983 report\n"
               "  --version   print the library version\n");
  return to == stdout ? 0 : 2;
}

int check() {
  const VehicleParams vp;
  const DerivedVehicle d = derive(vp);
  std::printf("simcar %s: component check values (loaded 100-ton hopper, App. C.4)\n\n", version_string());
  std::printf("Derived parameters                         simcar        report\n");
  std::printf("  body weight W_C, lb                    %10.0f       243,500\n", d.body_weight);
  std::printf("  static wheel load V_static, lb         %10.1f        32,868\n", d.static_wheel_load);
  std::printf("  MOM_1 = W_C R_CP / 2, lb in            %10.0f\n", d.roll_moment_centerplate);
  std::printf("  MOM_2 = W_C L_SB / 2, lb in            %10.0f\n", d.roll_moment_sidebearer);
  std::printf("  Phi_1, rad                             %10.3e      8.52e-04\n", d.roll_angle_centerplate);
  std::printf("  Phi_2, rad                             %10.3e      3.04e-03\n", d.roll_angle_sidebearer);
  std::printf("  Phi_3, rad                             %10.4f        0.0139\n\n", d.roll_angle_clearance);

  std::printf("Wheel/rail (§3.3, flange angle 67 deg)     simcar        report\n");
  const double delta = units::deg_to_rad(67.0);
  for (double mu : {0.375, 0.5}) {
    const double nadal = wheelrail::nadal_ratio(mu, delta);
    std::printf("  mu %.3f: Nadal L/V                     %10.4f        %s\n", mu, nadal,
                mu < 0.4 ? "1.0517" : "0.8521");
    std::printf("  mu %.3f: Nadal force, lb               %10.0f        %s\n", mu, nadal * d.static_wheel_load,
                mu < 0.4 ? "34,568" : "28,007");
  }
  const double mu = 0.375;
  std::printf("  mu V, lb (mu 0.375)                    %10.0f        12,325\n", mu * d.static_wheel_load);
  std::printf("  mu B W, lb in (mu 0.375)               %10.0f       733,367\n",
              mu * vp.half_contact_distance * 2.0 * d.static_wheel_load);
  std::printf("  P/W, Nadal for psi << 0                %10.2f          23.8\n\n",
              wheelrail::nadal_negative_angle_axle_ratio(mu, delta));

  std::printf("Table 5.2-1 balance elevation, in (2B = 58 in; report in brackets)\n");
  std::printf("  curve    15 mph           20 mph           25 mph\n");
  const double report[3][3] = {{0.761, 1.353, 2.114}, {1.522, 2.706, 4.059}, {2.283, 4.059, 6.342}};
  const double curves[3] = {5.0, 10.0, 15.0};
  for (int i = 0; i < 3; ++i) {
    std::printf("  %2.0f deg", curves[i]);
    for (int j = 0; j < 3; ++j) {
      const double e = track::balance_superelevation(curves[i], units::mph_to_in_s(15.0 + 5.0 * j), 58.0, vp.gravity);
      std::printf("  %6.3f [%5.3f]", e, report[i][j]);
    }
    std::printf("\n");
  }
  std::printf("  (the report's 4.059 for 10 deg at 25 mph repeats the 15 deg / 20 mph entry)\n\n");

  const suspension::Elements e = suspension::make_elements(vp);
  std::printf("Suspension breakpoints (App. B.3)\n");
  std::printf("  lateral spring at gib clearance, lb    %10.0f\n",
              suspension::lateral_spring(e, vp.gib_clearance).value);
  std::printf("  spring group free at extension, in     %10.2f  (force increment %.0f lb)\n",
              vp.spring_static_deflection, suspension::vertical_spring(e, vp.spring_static_deflection).value);
  std::printf("  spring group solid at compression, in  %10.2f  (force increment %.0f lb)\n", vp.spring_travel_to_solid,
              suspension::vertical_spring(e, -vp.spring_travel_to_solid).value);
  std::printf("  snubber saturates at rate, in/s        %10.2f\n", vp.snubber_friction_up / (0.5 * vp.snubber_slope));
  std::printf("  tramming torque at Psi_NT, lb in       %10.0f\n",
              suspension::tramming_torque(e, vp.tram_clearance_angle).value);
  return 0;
}

int run(int argc, char** argv) {
  std::string path, out = "out", interval, channels, format = "csv";
  std::vector<std::string> sets;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw InputError(flag, "needs a value");
      return argv[++i];
    };
    if (a == "--out")
      out = value("--out");
    else if (a == "--integrator")
      sets.push_back("integrator=\"" + value("--integrator") + "\"");
    else if (a == "--dt")
      sets.push_back("dt_s=" + value("--dt"));
    else if (a == "--set")
      sets.push_back(value("--set"));
    else if (a == "--output-interval")
      interval = value("--output-interval");
    else if (a == "--channels")
      channels = value("--channels");
    else if (a == "--format")
      format = value("--format");
    else if (a.rfind("--", 0) == 0)
      throw InputError(a, "unknown option (see simcar --help)");
    else if (path.empty())
      path = a;
    else
      throw InputError(a, "only one scenario file can be given");
  }
  if (format != "csv" && format != "hdf5")
    throw InputError("--format", "'" + format.substr(0, 40) + "' is not a format (csv or hdf5)");
  const simcar::Scenario s = simcar::load_scenario(path, sets);
  simcar::RunOptions opt;
  opt.out_dir = out;
  opt.format = format == "hdf5" ? simcar::OutputFormat::hdf5 : simcar::OutputFormat::csv;
  if (!interval.empty()) {  // "0.05s" or "10ft" (a bare number: seconds)
    const bool ft = interval.size() > 2 && interval.compare(interval.size() - 2, 2, "ft") == 0;
    const bool sec = !ft && interval.back() == 's';
    const std::string number = interval.substr(0, interval.size() - (ft ? 2 : sec ? 1 : 0));
    char* end = nullptr;
    const double v = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
      throw InputError("--output-interval",
                       "'" + interval.substr(0, 40) + "' is not a positive number of s or ft (e.g. 0.05s, 10ft)");
    (ft ? opt.output_interval_ft : opt.output_interval_s) = v;
  }
  if (!channels.empty()) opt.channels = simcar::channels_from_names(channels);
  const double projected = simcar::projected_output_bytes(s, opt);
  if (projected > 1e9)
    std::fprintf(stderr,
                 "simcar: warning: timeseries.csv will be about %.1f GB; --output-interval (e.g. 1ft) or --channels "
                 "make it smaller\n",
                 projected / 1e9);
  std::printf("simcar %s: %s\n  %s\n", version_string(), s.name.c_str(), s.description.c_str());
  std::printf("  integrator %s, dt %g s\n", name_of(s.integrator), s.dt_s);
  if (s.track.superelevation_in)
    std::printf("  %g mph; superelevation %.2f in as given\n", s.speed_mph, *s.track.superelevation_in);
  else  // the balance speed is its own field: changing speed_mph alone leaves the cant as it was
    std::printf("  %g mph on track canted for balance at %g mph (track.balance_speed_mph)\n", s.speed_mph,
                *s.track.balance_speed_mph);
  const simcar::RunResult r = simcar::run_scenario(s, opt);
  std::printf("  simulated %.2f s in %.3f s wall (%ld steps, %ld evaluations)\n", r.stats.simulated_time, r.wall_time_s,
              r.stats.steps, r.stats.evaluations);
  std::printf("  peak lead outer (axle 1 left) wheel lateral force: %.0f lbf\n", r.peak_axle1_left_force_lbf);
  const auto& dr = r.stats.derailment;
  if (dr.occurred)
    std::printf(
        "  DERAILED: axle %d %s wheel %.2f in beyond flange contact at %.1f ft (t = %.3f s); the run ends there\n",
        dr.axle, dr.left ? "left" : "right", dr.overlap, units::in_to_ft(dr.distance), dr.time);
  std::printf("\n");
  std::printf("  %-34s %12s %-5s %10s %9s %s\n", "measure", "peak", "unit", "at ft", "threshold", "crossed");
  for (const auto& me : r.measures)
    std::printf("  %-34s %12.4g %-5s %10.1f %9g %s\n", me.name, me.peak, me.unit, me.peak_at_ft, me.threshold,
                me.crossed ? "YES" : "no");
  std::printf("\n  wrote %s/timeseries.%s and %s/summary.json\n", out.c_str(), format == "hdf5" ? "h5" : "csv",
              out.c_str());
  return 0;
}

// a number as text that reads back to the same double (never std::to_string's 6 decimals)
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// the value after a flag
std::string flag_value(int argc, char** argv, int& i, const char* flag) {
  if (i + 1 >= argc) throw InputError(flag, "needs a value");
  return argv[++i];
}

double flag_number(int argc, char** argv, int& i, const char* flag) {
  const std::string v = flag_value(argc, argv, i, flag);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) throw InputError(flag, "'" + v + "' is not a number");
  return x;
}

int study(int argc, char** argv) {
  std::string path, out;
  simcar::StudyOptions so;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--resume")
      so.resume = true;
    else if (a == "--merge")
      so.merge = true;
    else if (a == "--out")
      out = flag_value(argc, argv, i, "--out");
    else if (a == "--jobs") {
      const double n = flag_number(argc, argv, i, "--jobs");
      if (n != std::floor(n) || n < 1 || n > 1024) throw InputError("--jobs", "must be a whole number 1-1024");
      so.jobs = static_cast<int>(n);
    } else if (a == "--shard") {  // K/N: part K of N
      const std::string v = flag_value(argc, argv, i, "--shard");
      char *end = nullptr, *end2 = nullptr;
      const long k = std::strtol(v.c_str(), &end, 10);
      const long n = *end == '/' ? std::strtol(end + 1, &end2, 10) : 0;
      if (*end != '/' || end == v.c_str() || end2 == end + 1 || *end2 != '\0' || k < 1 || n < k || n > 100000)
        throw InputError("--shard", "'" + v.substr(0, 40) + "' is not K/N with 1 <= K <= N <= 100000 (e.g. 3/16)");
      so.shard = static_cast<int>(k);
      so.shards = static_cast<int>(n);
    } else if (a.rfind("--", 0) == 0)
      throw InputError(a, "unknown option (see simcar --help)");
    else if (path.empty())
      path = a;
    else
      throw InputError(a, "only one study file can be given");
  }
  if (path.empty()) throw InputError("STUDY.json", "simcar study needs a study file");
  if (out.empty()) throw InputError("--out", "simcar study needs --out DIR");
  if (so.merge && (so.shards > 0 || so.resume)) throw InputError("--merge", "takes neither --shard nor --resume");
  const simcar::Study st = simcar::load_study(path);
  const bool tty = isatty(2) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::printf("simcar %s: study %s: %zu runs, %zu limit searches\n", version_string(), st.name.c_str(), st.runs.size(),
              st.limits.size());
  const auto progress = [&](int done, int total, int failed) {
    if (!tty) return;
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = done > 0 ? spent / done * (total - done) : 0.0;
    std::fprintf(stderr, "\r  %d/%d runs, %d failed, about %.0f s left   ", done, total, failed, left);
    if (done == total) std::fprintf(stderr, "\n");
  };
  const std::string dir = std::filesystem::path(path).parent_path().string();
  // the lock is held until the page is written too
  const simcar::StudyLock lock(out, so.shards > 0 ? so.shard : 0);
  const simcar::StudyOutcome o = simcar::run_study(st, dir.empty() ? "." : dir, out, so, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (so.resume)
    std::printf(
        "  reused %d of %d runs, %d of %d limit searches and %d of %d sweeps (inputs unchanged); ran the rest\n",
        o.runs_reused, o.runs, o.limits_reused, o.limits, o.sweeps_reused, o.sweeps);
  if (so.shards > 0) {
    // a part exits 0 when it is complete, failed runs or not (they are rows of the tables): the
    // merge, which a scheduler starts only after every part succeeded, reports them
    std::printf(
        "  part %d of %d: %d runs, %d limit searches, %d sweeps done in %.1f s, %d failed; wrote "
        "%s/shards/%d/manifest.json\n",
        so.shard, so.shards, o.runs, o.limits, o.sweeps, wall, o.failed, out.c_str(), so.shard);
    return 0;
  }
  // the page is the command's (apps/simcar/report.cpp); the library writes the results
  simcar::write_report(
      out, st.expected.empty() ? "" : (std::filesystem::path(dir.empty() ? "." : dir) / st.expected).string());
  if (so.merge) std::printf("  merged %d parts\n", o.parts);
  std::printf("  done in %.1f s, %d failed; wrote %s/results.csv and %s/results.json\n", wall, o.failed, out.c_str(),
              out.c_str());
  return o.failed == 0 ? 0 : 4;
}

int limit(int argc, char** argv) {
  simcar::LimitSearch s;
  s.id = "limit";
  std::string out;
  bool have_from = false, have_to = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vary")
      s.vary = flag_value(argc, argv, i, "--vary");
    else if (a == "--from")
      s.from = flag_number(argc, argv, i, "--from"), have_from = true;
    else if (a == "--to")
      s.to = flag_number(argc, argv, i, "--to"), have_to = true;
    else if (a == "--measure")
      s.measure = flag_value(argc, argv, i, "--measure");
    else if (a == "--tol")
      s.tol = flag_number(argc, argv, i, "--tol");
    else if (a == "--out")
      out = flag_value(argc, argv, i, "--out");
    else if (a == "--set") {
      const std::string kv = flag_value(argc, argv, i, "--set");
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw InputError("--set", "'" + kv + "' is not of the form dotted.path=value");
      s.set.emplace_back(kv.substr(0, eq), simcar::json_value_text(kv.substr(eq + 1)));
    } else if (a.rfind("--", 0) == 0)
      throw InputError(a, "unknown option (see simcar --help)");
    else if (s.scenario_path.empty())
      s.scenario_path = a;
    else
      throw InputError(a, "only one scenario file can be given");
  }
  if (s.vary.empty()) throw InputError("--vary", "needed: the dotted path of the field to vary");
  if (!have_from || !have_to) throw InputError("--from/--to", "both ends of the range are needed");
  if (!(s.tol > 0.0)) throw InputError("--tol", "must be > 0");
  simcar::measure_index(s.measure);
  {  // every --set path must exist before the first run
    std::vector<std::string> sets;
    for (const auto& [k, v] : s.set) sets.push_back(k + "=" + v);
    (void)simcar::load_scenario(s.scenario_path, sets);
  }
  const simcar::LimitResult r = simcar::find_limit(s, ".");
  std::printf("simcar %s: limit of %s for %s\n", version_string(), s.vary.c_str(), s.measure.c_str());
  for (const auto& p : r.probes)
    std::printf("  %s = %-10g %s = %-10.4g %s\n", s.vary.c_str(), p.value, s.measure.c_str(), p.measure,
                p.crossed ? "crossed" : "not crossed");
  if (r.critical_value)
    std::printf("  critical value: %.4g (bracket %.4g to %.4g)\n", *r.critical_value, r.bracket_low, r.bracket_high);
  else
    std::printf("  no critical value in [%g, %g]: %s\n", s.from, s.to, r.note.c_str());
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    io::write_file_whole((std::filesystem::path(out) / "limit.json").string(), simcar::limit_json_text(r));
    std::printf("  wrote %s/limit.json\n", out.c_str());
  }
  return 0;
}

int curve(int argc, char** argv) {
  std::vector<double> curves{3, 5, 8, 10, 12, 15}, mus{0.375}, gauges{56.5};
  std::string path, out;
  std::vector<std::string> sets;
  const auto list = [&](int& i, const char* flag) {
    std::vector<double> v;
    std::stringstream ss(flag_value(argc, argv, i, flag));
    std::string item;
    while (std::getline(ss, item, ',')) {
      char* end = nullptr;
      const double x = std::strtod(item.c_str(), &end);
      if (end == item.c_str() || *end != '\0') throw InputError(flag, "'" + item + "' is not a number");
      v.push_back(x);
    }
    return v;
  };
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--curves")
      curves = list(i, "--curves");
    else if (a == "--mu")
      mus = list(i, "--mu");
    else if (a == "--gauge")
      gauges = list(i, "--gauge");
    else if (a == "--out")
      out = flag_value(argc, argv, i, "--out");
    else if (a == "--set")
      sets.push_back(flag_value(argc, argv, i, "--set"));
    else if (a.rfind("--", 0) == 0)
      throw InputError(a, "unknown option (see simcar --help)");
    else
      path = a;
  }
  std::ostringstream csv;
  csv << "curve_deg,mu,gauge_in,speed_mph,axle,left_lateral_force_lbf,right_lateral_force_lbf,left_vertical_lbf,"
         "right_vertical_lbf,left_l_over_v,right_l_over_v,angle_of_attack_deg,lateral_in,yaw_moment_lbf_in\n";
  std::printf("simcar %s: steady curving (right-hand curves: the left wheel is the outer one; L/V outward +)\n",
              version_string());
  std::printf("%6s %6s %6s %4s %9s %9s %7s %7s %7s %10s\n", "curve", "mu", "gauge", "axle", "L outer", "L inner",
              "L/V out", "L/V in", "AoA deg", "M lb in");
  for (double g : gauges)
    for (double mu : mus)
      for (double c : curves) {
        std::vector<std::string> set = sets;
        set.push_back("track.curve_deg=" + number_text(c));
        set.push_back("wheel_rail.mu=" + number_text(mu));
        set.push_back("track.gauge_min_in=" + number_text(g));
        set.push_back("track.gauge_max_in=" + number_text(g));
        set.push_back("track.perturbed_rail_lengths=0");
        const simcar::Scenario s = simcar::load_scenario(path, set);
        const auto axles = simcar::steady_curving(s);
        for (int i = 0; i < 4; ++i) {
          const auto& a = axles[static_cast<std::size_t>(i)];
          const double lv_out = a.force_left / a.load_left, lv_in = -a.force_right / a.load_right;
          std::printf("%6g %6g %6g %4d %9.0f %9.0f %7.3f %7.3f %7.3f %10.0f\n", c, mu, g, i + 1, a.force_left,
                      a.force_right, lv_out, lv_in, a.angle_of_attack_deg, a.yaw_moment);
          csv << c << ',' << mu << ',' << g << ',' << s.speed_mph << ',' << i + 1 << ',' << a.force_left << ','
              << a.force_right << ',' << a.load_left << ',' << a.load_right << ',' << lv_out << ',' << lv_in << ','
              << a.angle_of_attack_deg << ',' << a.lateral_in << ',' << a.yaw_moment << '\n';
        }
      }
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    const std::string file = (std::filesystem::path(out) / "curve.csv").string();
    io::write_file_whole(file, csv.str());
    std::printf("wrote %s\n", file.c_str());
  }
  return 0;
}


// simcar modes: the linear model's modes at each speed (model/modes.hpp)
int modes(int argc, char** argv) {
  std::string path, out;
  std::vector<std::string> sets;
  double from = -1, to = -1, step = 1, rail_ft = -1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--speed-range") {
      const std::string v = flag_value(argc, argv, i, "--speed-range");
      double x[3] = {0, 0, 1};
      int n = 0;
      std::stringstream ss(v);
      for (std::string item; std::getline(ss, item, ':') && n < 3; ++n) {
        char* end = nullptr;
        x[n] = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end != '\0' || !std::isfinite(x[n]))
          throw InputError("--speed-range", "'" + v + "' is not A:B or A:B:STEP (mph)");
      }
      if (n < 2 || !(x[0] > 0) || x[1] < x[0] || !(x[2] > 0) || (x[1] - x[0]) / x[2] > 1000)
        throw InputError("--speed-range", "'" + v + "': needs 0 < A <= B and STEP > 0 (at most 1000 speeds), mph");
      from = x[0], to = x[1], step = x[2];
    } else if (a == "--rail-length") {
      rail_ft = flag_number(argc, argv, i, "--rail-length");
      require_in_range("--rail-length", rail_ft, 1.0, 400.0, "ft");
    } else if (a == "--out") out = flag_value(argc, argv, i, "--out");
    else if (a == "--set") sets.push_back(flag_value(argc, argv, i, "--set"));
    else if (a.rfind("--", 0) == 0) throw InputError(a, "unknown option (see simcar --help)");
    else if (path.empty()) path = a;
    else throw InputError(a, "only one scenario file can be given");
  }
  const simcar::Scenario base = simcar::load_scenario(path, sets);
  if (from < 0) from = to = base.speed_mph;
  if (rail_ft < 0) rail_ft = base.track.rail_length_ft;
  std::printf("simcar %s: modes of the linear model (small-motion slopes; friction slipping: snubbers and\n"
              "  centreplate at zero slope), massless trucks as in the report; resonance speed = f x %g ft rail\n",
              version_string(), rail_ft);
  nlohmann::json speeds = nlohmann::json::array();
  for (double v = from; v <= to + 1e-9; v += step) {
    std::vector<std::string> set = sets;
    set.push_back("speed_mph=" + number_text(v));
    const simcar::Scenario s = simcar::load_scenario(path, set);
    const simcar::Prepared p(s);
    nlohmann::json entry = {{"speed_mph", v}};
    for (bool slipping : {false, true}) {
      model::ModalOptions o;
      o.friction_slipping = slipping;
      const auto ms = model::modes(p.model, o);
      std::printf("\n  %g mph, %s\n  %9s %8s %13s  %s\n", v, slipping ? "friction slipping" : "small-motion slopes",
                  "f, Hz", "damping", "speed, mph", "dominant coordinates");
      nlohmann::json list = nlohmann::json::array();
      for (const auto& m : ms) {
        const double speed = units::in_s_to_mph(m.frequency_hz * units::ft_to_in(rail_ft));
        std::string dom;
        nlohmann::json jd = nlohmann::json::array();
        for (const auto& d : m.dominant) {
          char buf[80];
          std::snprintf(buf, sizeof buf, "%s%s %.0f%%", dom.empty() ? "" : ", ", model::dof_name(d.coordinate),
                        100.0 * d.share);
          dom += buf;
          jd.push_back({{"coordinate", model::dof_name(d.coordinate)}, {"share", d.share}});
        }
        if (m.frequency_hz > 0.0 && m.frequency_hz < 30.0)
          std::printf("  %9.3f %8.3f %13.1f  %s\n", m.frequency_hz, m.damping_ratio, speed, dom.c_str());
        list.push_back({{"frequency_hz", m.frequency_hz},
                        {"damping_ratio", m.damping_ratio},
                        {"eigenvalue", {m.real, m.imag}},
                        {"resonance_speed_mph", m.frequency_hz > 0.0 ? nlohmann::json(speed) : nlohmann::json(nullptr)},
                        {"dominant", jd}});
      }
      entry[slipping ? "friction_slipping" : "small_motion"] = list;
    }
    speeds.push_back(entry);
  }
  std::printf("\n  (oscillatory modes below 30 Hz shown; aperiodic ones in modes.json)\n");
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    const nlohmann::json doc = {{"simcar_version", version_string()},
                                {"scenario", nlohmann::json::parse(simcar::to_json_string(base))},
                                {"rail_length_ft", rail_ft},
                                {"speeds", speeds}};
    io::write_file_whole((std::filesystem::path(out) / "modes.json").string(), doc.dump(2) + "\n");
    std::printf("  wrote %s/modes.json\n", out.c_str());
  }
  return 0;
}

// simcar envelope: the safe envelope against the track classes (run/envelope.hpp)
int envelope(int argc, char** argv) {
  simcar::EnvelopeSpec spec;
  spec.speeds_mph = {10, 15, 20, 25};
  spec.curves_deg = {0, 5, 10, 15};
  spec.variables = {"gauge", "crosslevel", "alignment", "sinusoid"};
  spec.criteria = simcar::default_envelope_criteria();
  simcar::EnvelopeOptions options;
  std::string out = "out/envelope";
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--speeds") spec.speeds_mph = simcar::parse_speed_range(flag_value(argc, argv, i, "--speeds"));
    else if (a == "--curves")
      spec.curves_deg = simcar::parse_number_list(flag_value(argc, argv, i, "--curves"), "--curves", 0, 30, "deg");
    else if (a == "--vars") spec.variables = simcar::parse_name_list(flag_value(argc, argv, i, "--vars"), "--vars");
    else if (a == "--criteria")
      spec.criteria = simcar::parse_name_list(flag_value(argc, argv, i, "--criteria"), "--criteria");
    else if (a == "--tol") {
      spec.tol = flag_number(argc, argv, i, "--tol");
      if (!(spec.tol > 0.0)) throw InputError("--tol", "must be > 0 (in)");
    } else if (a == "--jobs") {
      const double n = flag_number(argc, argv, i, "--jobs");
      if (n != std::floor(n) || n < 1 || n > 1024) throw InputError("--jobs", "must be a whole number 1-1024");
      options.jobs = static_cast<int>(n);
    } else if (a == "--resume") options.resume = true;
    else if (a == "--out") out = flag_value(argc, argv, i, "--out");
    else if (a == "--set") {
      const std::string kv = flag_value(argc, argv, i, "--set");
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw InputError("--set", "'" + kv + "' is not of the form dotted.path=value");
      spec.set.emplace_back(kv.substr(0, eq), simcar::json_value_text(kv.substr(eq + 1)));
    } else if (a.rfind("--", 0) == 0) throw InputError(a, "unknown option (see simcar --help)");
    else if (spec.scenario_path.empty()) spec.scenario_path = a;
    else throw InputError(a, "only one scenario file can be given");
  }
  simcar::validate_envelope_spec(spec);
  options.out_dir = out;
  const bool tty = isatty(2) != 0;
  options.progress = [&](int done, int total) {
    if (tty) std::fprintf(stderr, "\r  %d/%d limit searches   %s", done, total, done == total ? "\n" : "");
  };
  std::printf("simcar %s: envelope of %s: %zu speeds x %zu curvatures x %zu variables\n", version_string(),
              spec.scenario_path.empty() ? "the sample scenario" : spec.scenario_path.c_str(), spec.speeds_mph.size(),
              spec.curves_deg.size(), spec.variables.size());
  const simcar::EnvelopeResult r = simcar::run_envelope(spec, options);
  const std::string json_text = simcar::envelope_json_text(r);
  simcar::write_envelope(r, out, {{"envelope.html", simcar::envelope_page_html(json_text)}});
  std::printf("%s", simcar::envelope_table_text(r).c_str());
  std::printf("  %d runs, %d searches read back, %d failed; wrote %s/envelope.json, envelope.csv, envelope.html\n",
              r.runs, r.resumed, r.failed, out.c_str());
  return r.failed == 0 ? 0 : 4;
}

// simcar verdicts DIR EXPECTED: the stated results against a study's output (run/expected.hpp)
int verdicts(int argc, char** argv) {
  if (argc != 4) throw InputError("verdicts", "usage: simcar verdicts STUDY_OUT_DIR EXPECTED.json");
  const auto rows = simcar::compare_stated_results(argv[2], argv[3]);
  int agree = 0, differ = 0, changed = 0;
  std::printf("simcar %s: stated results of %s against %s\n", version_string(), argv[3], argv[2]);
  for (const auto& r : rows) {
    agree += r.verdict == "agrees";
    differ += r.verdict == "differs";
    const bool moved = r.verdict != r.expected_verdict;
    changed += moved;
    std::printf("  %-7s %-10s %s%s\n      report: %s; simcar: %s\n", r.section.c_str(), r.verdict.c_str(),
                r.statement.c_str(), moved ? ("   <-- CHANGED, expected " + r.expected_verdict).c_str() : "",
                r.report.c_str(), r.ours.c_str());
  }
  std::printf("\n  %d agree, %d differ, %zu rows; %d verdicts differ from the expected file\n", agree, differ,
              rows.size(), changed);
  return changed == 0 ? 0 : 5;
}

// simcar track-check: the track of a scenario against 49 CFR 213 (track/part213.hpp)
int track_check(int argc, char** argv) {
  std::string path, out;
  std::vector<std::string> sets;
  int fra_class = 2;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--class") {
      const double c = flag_number(argc, argv, i, "--class");
      if (c != std::floor(c) || c < 1 || c > 5) throw InputError("--class", "must be a whole number 1-5");
      fra_class = static_cast<int>(c);
    } else if (a == "--out") out = flag_value(argc, argv, i, "--out");
    else if (a == "--set") sets.push_back(flag_value(argc, argv, i, "--set"));
    else if (a.rfind("--", 0) == 0) throw InputError(a, "unknown option (see simcar --help)");
    else if (path.empty()) path = a;
    else throw InputError(a, "only one scenario file can be given");
  }
  const simcar::Scenario s = simcar::load_scenario(path, sets);
  const simcar::Prepared p(s);
  const track::CheckResult r = track::check(p.geometry, fra_class);
  std::printf("simcar %s: track of %s against 49 CFR 213, class %d\n%s", version_string(), s.name.c_str(), fra_class,
              track::to_table(r).c_str());
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    io::write_file_whole((std::filesystem::path(out) / "exceptions.json").string(), track::to_json(r));
    std::printf("  wrote %s/exceptions.json\n", out.c_str());
  }
  return 0;
}

// simcar contact-table: the contact geometry of two profiles (contact/geometry.hpp)
int contact_table(int argc, char** argv) {
  std::string wheel, rail, out;
  contact::ContactSetup setup;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--wheel") wheel = flag_value(argc, argv, i, "--wheel");
    else if (a == "--rail") rail = flag_value(argc, argv, i, "--rail");
    else if (a == "--gauge") {
      setup.gauge_in = flag_number(argc, argv, i, "--gauge");
      require_in_range("--gauge", setup.gauge_in, 54.0, 60.0, "in");
    } else if (a == "--cant") {  // 1:N, or 0 for upright rails
      const std::string v = flag_value(argc, argv, i, "--cant");
      const auto colon = v.find(':');
      char* end = nullptr;
      const double n = colon == std::string::npos ? std::strtod(v.c_str(), &end) : std::strtod(v.c_str() + colon + 1, &end);
      const bool upright = colon == std::string::npos && n == 0.0;
      if (*end != '\0' || !(upright || (colon != std::string::npos && v.substr(0, colon) == "1" && n >= 5.0 && n <= 1000.0)))
        throw InputError("--cant", "'" + v.substr(0, 40) + "' is not 1:N (N from 5 to 1000) or 0");
      setup.rail_cant = upright ? 0.0 : 1.0 / n;
    } else if (a == "--out") out = flag_value(argc, argv, i, "--out");
    else throw InputError(a, "unknown option (see simcar --help)");
  }
  if (wheel.empty() || rail.empty()) throw InputError("--wheel/--rail", "both profiles are needed (examples/profiles/)");
  const contact::ContactTable t = contact::build_contact_table(contact::load_profile(wheel, contact::ProfileKind::wheel),
                                                               contact::load_profile(rail, contact::ProfileKind::rail), setup);
  const std::string csv = contact::contact_table_csv(t);
  std::printf("simcar %s: contact geometry of %s on %s, gauge %g in, cant %g\n", version_string(), wheel.c_str(),
              rail.c_str(), setup.gauge_in, setup.rail_cant);
  std::printf("  flange contact at a shift of %.4f in, flange angle %.1f deg\n", t.flange_contact_y(),
              units::rad_to_deg(t.flange_max_angle()));
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    io::write_file_whole((std::filesystem::path(out) / "contact.csv").string(), csv);
    std::printf("  wrote %s/contact.csv\n", out.c_str());
  }
  return 0;
}
}  // namespace

// docs/parameters.md, from the parameter lists (visit_fields of VehicleParams, WheelRailParams)
std::string parameters_markdown() {
  std::string md =
      "# Parameters of the car and the wheel/rail pair\n\n"
      "Generated by `simcar parameters` from the parameter lists the loader reads with (`visit_fields` in\n"
      "`libsimcar/include/simcar/params/`). Defaults are the loaded 100-ton hopper of the 1983 report's\n"
      "parameter table (App. C.4) and its wheel/rail pair (§3.3); a scenario's `vehicle` and `wheel_rail`\n"
      "objects, or a vehicle file, give them by these names. Units are inch, pound-force, second, radian.\n"
      "The scenario's wheel_rail.mu defaults to 0.5 (the report's sample run), the parameter struct's to 0.375.\n\n";
  const auto table = [&](const char* title, auto params) {
    md += std::string("## ") + title + "\n\n| name | default | unit | allowed | what it is |\n|---|---|---|---|---|\n";
    visit_fields(params, [&](const char* name, double& v, const char* unit, double lo, double hi, const char* doc) {
      md += std::string("| `") + name + "` | " + simcar::detail::format_number(v) + " | " + unit + " | " +
            simcar::detail::format_number(lo) + " to " + simcar::detail::format_number(hi) + " | " + doc + " |\n";
    });
    md += "\n";
  };
  table("Vehicle (`vehicle.*`)", simcar::VehicleParams{});
  table("Wheel/rail pair (`wheel_rail.*`)", simcar::WheelRailParams{});
  return md;
}

// docs/channels.md, from the one channel list (output/channel_list.hpp)
std::string channels_markdown() {
  std::string md =
      "# Output channels\n\n"
      "Generated by `simcar channels` from the channel list (`libsimcar/include/simcar/output/channel_list.hpp`).\n"
      "Channels 1-87 are those of the 1983 report's output list (App. C.5), in its order; the rest are simcar's.\n"
      "Each is a column of timeseries.csv (after `time_s` and `distance_ft`, axle 1's distance along the track)\n"
      "and an entry of summary.json's `peaks`. Angles are in degrees where the report printed degrees; lateral\n"
      "positions are positive toward the left rail, forces positive toward the left (see docs/vehicle.md for the\n"
      "frame and the readings of each channel).\n\n"
      "| # | name | unit | what it is |\n|---|---|---|---|\n";
  const auto& table = simcar::output::channel_table();
  for (std::size_t k = 0; k < table.size(); ++k)
    md += "| " + std::to_string(k + 1) + (k >= simcar::output::kReportChannels ? " (simcar)" : "") + " | `" +
          table[k].name + "` | " + table[k].unit + " | " + table[k].description + " |\n";
  return md;
}

int main(int argc, char** argv) {
  try {
    if (argc < 2) return usage(stderr);
    const std::string cmd = argv[1];
    if (cmd == "check") return check();
    if (cmd == "run") return run(argc, argv);
    if (cmd == "study") return study(argc, argv);
    if (cmd == "limit") return limit(argc, argv);
    if (cmd == "curve") return curve(argc, argv);
    if (cmd == "envelope") return envelope(argc, argv);
    if (cmd == "modes") return modes(argc, argv);
    if (cmd == "verdicts") return verdicts(argc, argv);
    if (cmd == "track-check") return track_check(argc, argv);
    if (cmd == "contact-table") return contact_table(argc, argv);
    if (cmd == "defaults") {
      std::printf("%s\n", simcar::to_json_string(simcar::load_scenario("", {})).c_str());
      return 0;
    }
    if (cmd == "parameters") {  // docs/parameters.md: the car's and the wheel/rail pair's parameters
      std::fputs(parameters_markdown().c_str(), stdout);
      return 0;
    }
    if (cmd == "channels") {  // docs/channels.md: the channel table as Markdown
      std::fputs(channels_markdown().c_str(), stdout);
      return 0;
    }
    if (cmd == "schema") {  // the scenario's JSON Schema, from the loader's field lists
      std::fputs(simcar::scenario_schema_text().c_str(), stdout);
      return 0;
    }
    if (cmd == "--version") {
      std::printf("simcar %s\n", version_string());
      return 0;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") return usage(stdout);
    std::fprintf(stderr, "simcar: unknown command '%s'\n", cmd.c_str());
    return usage(stderr);
  } catch (const simcar::InputError& ex) {
    std::fprintf(stderr, "simcar: input error: %s\n", ex.what());
    return 2;
  } catch (const simcar::OutputError& ex) {
    std::fprintf(stderr, "simcar: output error: %s\n", ex.what());
    return 6;
  } catch (const std::filesystem::filesystem_error& ex) {
    std::fprintf(stderr, "simcar: output error: %s\n", ex.what());
    return 6;
  } catch (const simcar::NumericalError& ex) {
    std::fprintf(stderr, "simcar: the run failed: %s\n", ex.what());
    return 3;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "simcar: error: %s\n", ex.what());
    return 1;
  }
}
