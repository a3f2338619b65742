// Writes the wheelset characteristic curves of §3.3.3 and §3.4.3 to CSV, to be plotted
// against the report's Figs. 3.3-3 to 3.3-8 and 3.4-5 to 3.4-13:
//
//   wheelset_characteristics [OUT_DIR]      (default: the current directory)
//
// writes OUT_DIR/wheelset_characteristics.csv, one row per point, in long format:
//   figure, curve_deg, psi_deg, load_ratio_left, y_in, p_over_w, m_over_mu_b_w,
//   left_l_over_v, right_l_over_v, flanging
// P/W is the net axle force on the rails over the axle load (+ toward the left, outer rail
// of a right-hand curve), M/(mu B W) the axle yaw moment on the rails (+ as the report's T_z).
// New AAR 1:20 wheels on new 132 lb rail, mu = 0.375, delta = 67 deg, gauge 56.5 in
// (CR = 0.325 in). The file is written to a temporary name and renamed when complete.
#include <cstdio>
#include <fstream>
#include <string>

#include "simcar/io/files.hpp"
#include "simcar/simcar.hpp"

namespace {

using simcar::units::deg_to_rad;

struct Writer {
  std::ofstream& out;
  const simcar::wheelrail::Law& law;
  double cr;
  void row(const char* figure, double curve_deg, double psi_deg, double r_left, double y) {
    const auto c = simcar::wheelrail::characteristic(law, curve_deg, y, deg_to_rad(psi_deg), r_left, cr);
    out << figure << ',' << curve_deg << ',' << psi_deg << ',' << r_left << ',' << y << ',' << c.p_over_w << ','
        << c.m_over_mu_b_w << ',' << c.left_l_over_v << ',' << c.right_l_over_v << ',' << c.flanging << '\n';
  }
};

}  // namespace

int main(int argc, char** argv) try {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const std::string path = dir + "/wheelset_characteristics.csv";
  const simcar::VehicleParams vp;
  const simcar::WheelRailParams wp = simcar::WheelRailParams::new_wheels();
  const simcar::wheelrail::Law law = simcar::wheelrail::make_law(vp, wp);
  simcar::io::AtomicFile file(path);
  Writer w{file.stream(), law, wp.semi_clearance(56.5)};
  w.out.precision(6);
  w.out << "figure,curve_deg,psi_deg,load_ratio_left,y_in,p_over_w,m_over_mu_b_w,left_l_over_v,right_l_over_v,"
           "flanging\n";
  // Fig. 3.3-3: P/W against psi, tangent, equal loads, at fixed y (tread and beyond flange contact)
  for (double y : {0.0, 0.2, 0.325, 0.35, 0.4, 0.5, 0.75, 1.0})
    for (int i = -40; i <= 40; ++i) w.row("3.3-3", 0.0, 0.05 * i, 1.0, y);
  // Fig. 3.3-4: P/W against y at fixed psi
  for (double psi : {-1.0, -0.5, 0.0, 0.3, 0.6, 0.9, 1.5})
    for (int i = -200; i <= 200; ++i) w.row("3.3-4", 0.0, psi, 1.0, 0.005 * i);
  // Figs. 3.3-5 to 3.3-8: M/(mu B W) against y in curves of 0, 5, 10, 15 deg at the steady
  // leading-axle angles of attack of §3.4.3
  const double curves[4] = {0.0, 5.0, 10.0, 15.0};
  const double attack[4] = {0.0, 0.3, 0.6, 0.9};
  const char* moment_fig[4] = {"3.3-5", "3.3-6", "3.3-7", "3.3-8"};
  for (int k = 0; k < 4; ++k)
    for (int i = -200; i <= 200; ++i) w.row(moment_fig[k], curves[k], attack[k], 1.0, 0.005 * i);
  // Figs. 3.4-5 to 3.4-7 (3.4-11 to 3.4-13): M/(mu B W) against P/W, leading axle, for the
  // load ratios R = 0.5, 1.0, 1.5 of the flanging (left) wheel; and the trailing axle (psi = 0)
  const char* load_fig[3] = {"3.4-5", "3.4-6", "3.4-7"};
  const double ratios[3] = {0.5, 1.0, 1.5};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i <= 200; ++i) w.row(load_fig[r], curves[k], attack[k], ratios[r], 0.005 * i);
      if (r == 1)
        for (int i = 0; i <= 200; ++i) w.row("3.4-9", curves[k], 0.0, 1.0, 0.005 * i);
    }
  file.commit();
  std::printf("wrote %s\n", path.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "wheelset_characteristics: %s\n", e.what());
  return 1;
}
