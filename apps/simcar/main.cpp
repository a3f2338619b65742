// simcar: the command-line tool. A thin driver: every number it prints is computed by the
// library. Subcommands:
//   simcar run [SCENARIO.json] [--out DIR] [--integrator NAME] [--dt S] [--set path=value ...]
//                     one run; no scenario: the report's sample run (Figs. 5.2-1 to 5.2-11)
//   simcar defaults   the default scenario, every field, as JSON
//   simcar check      the component check values of the report (Nadal limits, friction
//                     moments, derived parameters, Table 5.2-1, element breakpoints)
//   simcar --version
// Exit codes: 0 done, 1 unexpected error, 2 bad input (usage, scenario), 3 the run failed
// numerically (no result files are left behind).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "simcar/io/run.hpp"
#include "simcar/simcar.hpp"

namespace {

using namespace simcar;

int usage(std::FILE* to) {
  std::fprintf(to,
               "usage: simcar <command>\n"
               "  run [SCENARIO.json] [--out DIR] [--integrator full|reduced-lagged|reduced-newton]\n"
               "      [--dt S] [--set dotted.path=value ...]\n"
               "              run a scenario (default: the report's sample run), write\n"
               "              DIR/timeseries.csv and DIR/summary.json (DIR default: out)\n"
               "  defaults    print the default scenario (every field) as JSON\n"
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
  std::printf("  lateral spring at gib clearance, lb    %10.0f\n", suspension::lateral_spring(e, vp.gib_clearance).value);
  std::printf("  spring group free at extension, in     %10.2f  (force increment %.0f lb)\n",
              vp.spring_static_deflection, suspension::vertical_spring(e, vp.spring_static_deflection).value);
  std::printf("  spring group solid at compression, in  %10.2f  (force increment %.0f lb)\n",
              vp.spring_travel_to_solid, suspension::vertical_spring(e, -vp.spring_travel_to_solid).value);
  std::printf("  snubber saturates at rate, in/s        %10.2f\n", vp.snubber_friction_up / (0.5 * vp.snubber_slope));
  std::printf("  tramming torque at Psi_NT, lb in       %10.0f\n",
              suspension::tramming_torque(e, vp.tram_clearance_angle).value);
  return 0;
}

int run(int argc, char** argv) {
  std::string path, out = "out";
  std::vector<std::string> sets;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw InputError(flag, "needs a value");
      return argv[++i];
    };
    if (a == "--out") out = value("--out");
    else if (a == "--integrator") sets.push_back("integrator=\"" + value("--integrator") + "\"");
    else if (a == "--dt") sets.push_back("dt_s=" + value("--dt"));
    else if (a == "--set") sets.push_back(value("--set"));
    else if (a.rfind("--", 0) == 0) throw InputError(a, "unknown option (see simcar --help)");
    else if (path.empty()) path = a;
    else throw InputError(a, "only one scenario file can be given");
  }
  const io::Scenario s = io::load_scenario(path, sets);
  std::printf("simcar %s: %s\n  %s\n", version_string(), s.name.c_str(), s.description.c_str());
  std::printf("  integrator %s, dt %g s\n", s.integrator.c_str(), s.dt_s);
  io::RunOptions opt;
  opt.out_dir = out;
  const io::RunResult r = io::run_scenario(s, opt);
  std::printf("  simulated %.2f s in %.3f s wall (%ld steps, %ld evaluations)\n", r.stats.simulated_time,
              r.wall_time_s, r.stats.steps, r.stats.evaluations);
  std::printf("  peak lead outer (axle 1 left) wheel lateral force: %.0f lbf\n", r.peak_axle1_left_force_lbf);
  const auto& dr = r.stats.derailment;
  if (dr.occurred)
    std::printf("  DERAILED: axle %d %s wheel %.2f in beyond flange contact at %.1f ft (t = %.3f s); the run ends there\n",
                dr.axle, dr.left ? "left" : "right", dr.overlap, units::in_to_ft(dr.distance), dr.time);
  std::printf("\n");
  std::printf("  %-34s %12s %-5s %10s %9s %s\n", "measure", "peak", "unit", "at ft", "threshold", "crossed");
  for (const auto& me : r.measures)
    std::printf("  %-34s %12.4g %-5s %10.1f %9g %s\n", me.name, me.peak, me.unit, me.peak_at_ft, me.threshold,
                me.crossed ? "YES" : "no");
  std::printf("\n  wrote %s/timeseries.csv and %s/summary.json\n", out.c_str(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) return usage(stderr);
    const std::string cmd = argv[1];
    if (cmd == "check") return check();
    if (cmd == "run") return run(argc, argv);
    if (cmd == "defaults") {
      std::printf("%s\n", io::to_json_string(io::load_scenario("", {})).c_str());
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
  } catch (const simcar::NumericalError& ex) {
    std::fprintf(stderr, "simcar: the run failed: %s\n", ex.what());
    return 3;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "simcar: error: %s\n", ex.what());
    return 1;
  }
}
