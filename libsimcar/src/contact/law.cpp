// The profile-based wheel/rail law (contact/law.hpp).
#include "simcar/contact/law.hpp"

#include <algorithm>
#include <cmath>

#include "simcar/core/error.hpp"

namespace simcar::contact {

void validate(const ProfileLawParams& p) {
  require_in_range("profile_law.friction", p.friction, 1e-3, 1.5, "");
  require_in_range("profile_law.creep_factor", p.creep_factor, 1e-3, 2.0, "");
  require_in_range("profile_law.fastsim_nx", p.fastsim_nx, 1, 400, "");
  require_in_range("profile_law.fastsim_ny", p.fastsim_ny, 1, 400, "");
  if (!std::isfinite(p.nominal_semi_clearance_in))
    throw InputError("profile_law.nominal_semi_clearance_in",
                     "not set: give the semi_clearance the vehicle passes at the table's gauge (e.g. "
                     "WheelRailParams::semi_clearance(gauge_in))");
  require_in_range("profile_law.nominal_semi_clearance_in", p.nominal_semi_clearance_in, 0.0, 5.0, "in");
  require_in_range("profile_law.equilibrium_floor", p.equilibrium_floor, 1e-4, 1.0, "");
  require_in_range("profile_law.rail_lateral_stiffness", p.rail_lateral_stiffness, 0.0, 1e12, "lb/in");
}

ProfileLaw make_profile_law(std::shared_ptr<const ContactTable> table, const ProfileLawParams& params) {
  if (!table) throw InputError("profile_law.table", "no contact table given");
  validate(params);
  ProfileLaw law;
  law.table = std::move(table);
  law.params = params;
  law.shear_modulus = law.table->setup().material.shear_modulus();
  return law;
}

namespace {

// A wheel's two slots with the cosine and sine of their contact angles, taken once per lookup
// (the load split's two passes, the creep forces and the force on the rail all use them).
struct Slots {
  const ContactPoint* p;
  double cos[2], sin[2];
  explicit Slots(const ContactPoint* points) : p(points) {
    for (int k = 0; k < 2; ++k) {
      cos[k] = std::cos(p[k].angle);
      sin[k] = std::sin(p[k].angle);
    }
  }
  Slots(const ContactPoint* points, const double* c, const double* s) : p(points) {  // taken before
    for (int k = 0; k < 2; ++k) {
      cos[k] = c[k];
      sin[k] = s[k];
    }
  }
};

// Elastic split of a wheel's vertical load V over its two slots (law.hpp): both see the
// vertical approach D; N_k = K_k (D - g_k)^(3/2), K_k = (cos(angle_k)/approach_k)^(3/2) (Hertz,
// N = (delta/approach)^(3/2) with the normal approach delta = (D - g) cos(angle)); D from
// sum N_k e_k = V, e_k = max(cos(angle_k) + s tau_k sin(angle_k), floor). Also n13_k = N_k^(1/3)
// = sqrt(r_k (D - g_k)), r_k = cos(angle_k)/approach_k, which the contact ellipse's size needs,
// without a cube root. `start`: in, an approach D to start Newton from (the first pass's, for
// the second); out, the approach found.
void split_load(const Slots& sl, double v, const double* tau, double s, double floor, double* n, double* n13,
                double* start = nullptr) {
  const ContactPoint* p = sl.p;
  n[0] = n[1] = n13[0] = n13[1] = 0.0;
  if (!(v > 0.0)) return;
  double c[2], e[2], r[2];
  for (int k = 0; k < 2; ++k) {
    const double ca = sl.cos[k];
    e[k] = std::max(ca + s * tau[k] * sl.sin[k], floor);
    r[k] = ca / p[k].approach_coef;
    c[k] = r[k] * std::sqrt(r[k]) * e[k];  // sum c_k x^(3/2) = V
  }
  const int i = p[flange].gap < p[tread].gap ? flange : tread;
  const int j = 1 - i;
  const double q = v / c[i];
  const double alone = std::cbrt(q * q);  // D - g_i with slot i alone
  const double d_up = p[i].gap + alone;
  if (p[j].gap >= d_up) {
    n[i] = v / e[i];
    n13[i] = std::sqrt(r[i] * alone);
    if (start) *start = d_up;
    return;
  }
  // both touch: Newton on the convex, increasing h(D) = sum c_k (D - g_k)_+^(3/2) - V, whose
  // root lies between g_j and d_up (slot i alone), above d_lo (both slots at the larger gap).
  // From `start` when it lies in (g_j, d_up), otherwise from d_lo (a start left of the root
  // overshoots to its right in the first step, by the convexity; steps are kept below d_up),
  // it stops once a step is below 1e-8 of the approach (the next would be below 1e-16). On
  // the profile-law sample run (2.5 million two-slot solves) this takes 4.3 evaluations of h a
  // solve; from d_up, to |h| <= 1e-13 V as before, it took 6.3
  double d;
  if (start && *start > p[j].gap && *start < d_up) {
    d = *start;
  } else {
    const double share = c[i] / (c[i] + c[j]);
    d = p[j].gap + alone * std::cbrt(share * share);  // d_lo
  }
  for (int it = 0; it < 30; ++it) {
    double h = -v, dh = 0.0;
    for (int k = 0; k < 2; ++k) {
      const double x = d - p[k].gap;
      if (x <= 0.0) continue;
      const double sx = std::sqrt(x);
      h += c[k] * x * sx;
      dh += 1.5 * c[k] * sx;
    }
    if (std::fabs(h) <= 1e-13 * v || !(dh > 0.0)) break;
    const double step = h / dh;
    d = std::min(d - step, d_up);
    if (std::fabs(step) <= 1e-8 * (d - p[i].gap)) break;  // converged quadratically: the next step is below 1e-16
  }
  if (start) *start = d;
  for (int k = 0; k < 2; ++k) {
    const double x = d - p[k].gap;
    if (x <= 0.0) continue;
    n13[k] = std::sqrt(r[k] * x);
    n[k] = c[k] / e[k] * x * std::sqrt(x);
  }
}

struct Kinematics {
  double omega_over_v;  // 1/in
  double y_dot_over_v;
  double psi;
  double psi_dot_over_v;  // 1/in
};

// Creepages and creep force on the wheel (contact frame) of one loaded contact.
void contact_force(const ProfileLaw& law, const ContactPoint& p, double ca, double s, double normal, double n13,
                   const Kinematics& k, double* xi, double* eta, double* spin, double* fx, double* ft) {
  *xi = 1.0 - k.omega_over_v * p.radius - s * p.lateral * k.psi_dot_over_v;
  *eta = p.lateral_creep_factor * k.y_dot_over_v - k.psi * ca;
  *spin = -s * k.omega_over_v * p.sin_axle_angle + k.psi_dot_over_v * ca;
  const Ellipse el{p.a_coef * n13, p.b_coef * n13};
  const double f = law.params.creep_factor;
  const KalkerCoefficients c{f * p.c11, f * p.c22, f * p.c23};
  CreepForce cf;
  if (law.params.saturation == Saturation::fastsim) {
    cf = fastsim(el, normal, law.params.friction, law.shear_modulus, c, *xi, *eta, *spin, law.params.fastsim_nx,
                 law.params.fastsim_ny);
  } else {
    cf = cubic_saturation(linear_creep(el, law.shear_modulus, c, *xi, *eta, *spin), law.params.friction * normal);
  }
  *fx = cf.fx;
  *ft = cf.fy;
}

}  // namespace

wheelrail::WheelsetForces wheelset_forces(const ProfileLaw& law, const wheelrail::WheelsetState& w) {
  return wheelset_forces(law, w, nullptr);
}

namespace {

// One wheel at table shift q: normal loads (two passes of the vertical equilibrium), creep
// forces, and its lateral force on the rail. In two parts: the geometry and the first pass of
// the load split (tau = 0), which do not depend on the wheelset's motion (load_side), and the
// creep forces, the second pass and the force on the rail (creep_side). The first part at the
// rigid position serves both the free-rolling omega and the first solve of each side.
struct SideResult {
  ContactRow row;
  double cos[2] = {1, 1}, sin[2] = {0, 0};  // of the side's slots' contact angles in `row` (load_side)
  double slope = 1;                         // dyc/dy at q (load_side)
  double approach = std::numeric_limits<double>::quiet_NaN();  // the first pass's approach
  double normal[2] = {0, 0};
  double n13[2] = {0, 0};  // normal^(1/3)
  double xi[2] = {0, 0}, eta[2] = {0, 0}, spin[2] = {0, 0}, fx[2] = {0, 0}, ft[2] = {0, 0};
  double lateral = 0;         // on the rail, + left
  double flange_lateral = 0;  // of the flange slot, on the rail, outward
};

void load_side(const ProfileLaw& law, int side, double q, double load, SideResult& r) {
  law.table->lookup(law.table->rail_level_shift(q), static_cast<Side>(side), r.row);
  // dyc/dy, the rail-level rate of the lateral creepage: the map is piecewise linear, its slope
  // steps at every node (from 1.8 to 6.8 to 1.0 within 0.0001 in where the flange takes the
  // contact on AAR-1B/136RE), and a step in it is a step in the lateral creep force at any
  // ydot: the central difference over one table step instead, continuous in y (the same
  // derivative to first order; on the treads, where the map is nearly straight, it hardly
  // differs)
  const double dq = law.table->rows()[1].y - law.table->rows()[0].y;
  r.slope = (law.table->rail_level_shift(q + dq) - law.table->rail_level_shift(q - dq)) / (2.0 * dq);
  const double s = side == left ? 1.0 : -1.0;
  const double tau[2] = {0.0, 0.0};
  r.approach = std::numeric_limits<double>::quiet_NaN();  // no start for the first pass
  const Slots sl(r.row.point[side]);
  for (int k = 0; k < 2; ++k) {
    r.cos[k] = sl.cos[k];
    r.sin[k] = sl.sin[k];
  }
  split_load(sl, load, tau, s, law.params.equilibrium_floor, r.normal, r.n13, &r.approach);
}

void creep_side(const ProfileLaw& law, int side, double load, const Kinematics& kin0, SideResult& r) {
  Kinematics kin = kin0;
  kin.y_dot_over_v *= std::min(r.slope, 20.0);  // the rail-level rate, capped at the turning point
  const Slots sl(r.row.point[side], r.cos, r.sin);
  const double s = side == left ? 1.0 : -1.0;
  double tau[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    if (r.normal[k] <= 0.0) continue;
    contact_force(law, sl.p[k], sl.cos[k], s, r.normal[k], r.n13[k], kin, &r.xi[k], &r.eta[k], &r.spin[k], &r.fx[k],
                  &r.ft[k]);
    tau[k] = r.ft[k] / r.normal[k];
  }
  // pass 2: the vertical equilibrium with the tangential forces (Nadal's balance), then the
  // creep forces at the corrected normal loads
  double approach = r.approach;
  split_load(sl, load, tau, s, law.params.equilibrium_floor, r.normal, r.n13, &approach);
  r.lateral = 0.0;
  r.flange_lateral = 0.0;
  for (int k = 0; k < 2; ++k) {
    if (r.normal[k] <= 0.0) {
      r.fx[k] = r.ft[k] = 0.0;
      continue;
    }
    contact_force(law, sl.p[k], sl.cos[k], s, r.normal[k], r.n13[k], kin, &r.xi[k], &r.eta[k], &r.spin[k], &r.fx[k],
                  &r.ft[k]);
    // on the rail: -(N n + T t) with n = (-s sin, cos), t = (cos, s sin) in (y, z)
    const double fl = s * r.normal[k] * sl.sin[k] - r.ft[k] * sl.cos[k];
    r.lateral += fl;
    if (k == flange) r.flange_lateral = std::max(0.0, s * fl);
  }
}

}  // namespace

wheelrail::WheelsetForces wheelset_forces(const ProfileLaw& law, const wheelrail::WheelsetState& w,
                                          ContactDetail* detail) {
  const ContactTable& table = *law.table;
  const ProfileLawParams& prm = law.params;
  const double d = w.semi_clearance - prm.nominal_semi_clearance_in;  // each rail moved outward by d
  const double q0[2] = {w.y - d, w.y + d};
  const double load[2] = {w.load_left, w.load_right};
  // free rolling: omega from the load-weighted radii of both wheels, at the rigid positions
  // and the geometric (tau = 0) load split
  SideResult rigid[2];
  double rbar[2];
  for (int s = 0; s < 2; ++s) {
    load_side(law, s, q0[s], load[s], rigid[s]);
    const ContactPoint* p = rigid[s].row.point[s];
    const double* n = rigid[s].normal;
    const double sum = n[0] + n[1];
    rbar[s] = sum > 0.0 ? (n[0] * p[0].radius + n[1] * p[1].radius) / sum
                        : primary(rigid[s].row, static_cast<Side>(s)).radius;
  }
  const double inv_v = 1.0 / w.speed;
  const Kinematics kin{2.0 / (rbar[0] + rbar[1]), w.y_dot * inv_v, w.psi, w.psi_dot * inv_v};

  // the flanged rail gives way laterally: its table shift is q = q0 - F_flange(q)/K, the root
  // of h(q) = q - q0 + F_flange(q)/K in the side's own shift (+ toward its rail). Where the
  // flange force does not fall as the wheel moves toward its rail, h' >= 1 and the root lies
  // between any x and x - h(x): from a start x (q0; or, on the second pass, the root found on
  // the first) that bracket is tight, and regula falsi (Anderson-Bjorck) closes it in about 5
  // evaluations (24 by the wide bracket and an Illinois step on every iterate, before). Where
  // the flange force falls (the limit point of the quasi-static rail, docs/contact.md), the
  // bracket [q0 - 4 V/K, q0] holds the root instead, since a flange's L/V stays below
  // tan(75.96 deg) = 4. Returns the root (the side's own shift); NaN when the rail does not
  // give way. `r` is left at the root.
  auto solve_side = [&](int s, const Kinematics& k, SideResult& r, double start) {
    const double sg = s == left ? 1.0 : -1.0;  // the side's outward direction in y
    const double qs0 = sg * q0[s];             // the side's own shift, + toward its rail
    const double k_rail = prm.rail_lateral_stiffness;
    r = rigid[s];
    creep_side(law, s, load[s], k, r);
    if (!(k_rail > 0.0 && r.flange_lateral > 0.0 && load[s] > 0.0)) return std::nan("");
    double at = qs0;  // where r was evaluated last
    const auto h = [&](double x) {
      load_side(law, s, sg * x, load[s], r);
      creep_side(law, s, load[s], k, r);
      at = x;
      return x - qs0 + r.flange_lateral / k_rail;
    };
    const double x0 = std::isfinite(start) ? std::min(start, qs0) : qs0;
    const double h0 = x0 == qs0 ? r.flange_lateral / k_rail : h(x0);
    const double x1 = x0 - h0, h1 = h(x1);
    double a = x1, ha = h1, b = x0, hb = h0;  // h(a) <= 0 <= h(b)
    if (h0 < 0.0) {
      a = x0, ha = h0, b = x1, hb = h1;
    }
    if (!(ha <= 0.0 && hb >= 0.0)) {  // a falling flange force: the wide bracket
      b = qs0;
      hb = h(b);
      a = qs0 - 4.0 * load[s] / k_rail;
      ha = h(a);
    }
    double x = hb == 0.0 ? b : a;
    int replaced = 0;  // the end the last iterate replaced: +1 b, -1 a
    for (int it = 0; it < 60 && ha < 0.0 && hb > 0.0; ++it) {
      x = (a * hb - b * ha) / (hb - ha);
      const double hx = h(x);
      if (std::fabs(hx) < 1e-10 || b - a < 1e-12) break;
      // Anderson-Bjorck: when the same end is replaced twice running, the end kept has its
      // value scaled by 1 - hx/h(end replaced) (by 1/2 where that is not positive), so that
      // the kept end moves too
      if (hx > 0.0) {
        if (replaced == +1) {
          const double m = 1.0 - hx / hb;
          ha *= m > 0.0 ? m : 0.5;
        }
        b = x;
        hb = hx;
        replaced = +1;
      } else {
        if (replaced == -1) {
          const double m = 1.0 - hx / ha;
          hb *= m > 0.0 ? m : 0.5;
        }
        a = x;
        ha = hx;
        replaced = -1;
      }
    }
    if (at != x) h(x);
    return x;
  };
  SideResult res[2];
  double root[2];
  bool gave = false;
  for (int s = 0; s < 2; ++s) {
    root[s] = solve_side(s, kin, res[s], std::nan(""));
    gave = gave || std::isfinite(root[s]);
  }
  if (gave) {
    // a rail gave way: the contacts moved from the rigid positions omega was taken at, so
    // omega once more from the load-weighted radii of the contacts found (one correction, no
    // iteration: the result stays a continuous function of the state), and both sides again
    double rb[2];
    for (int s = 0; s < 2; ++s) {
      const ContactPoint* p = res[s].row.point[s];
      const double sum = res[s].normal[0] + res[s].normal[1];
      rb[s] = sum > 0.0 ? (res[s].normal[0] * p[0].radius + res[s].normal[1] * p[1].radius) / sum : rbar[s];
    }
    const Kinematics kin2{2.0 / (rb[0] + rb[1]), kin.y_dot_over_v, kin.psi, kin.psi_dot_over_v};
    for (int s = 0; s < 2; ++s) solve_side(s, kin2, res[s], root[s]);
  }

  wheelrail::WheelsetForces out;
  double xi_right = 0.0, n_right = 0.0;
  for (int s = 0; s < 2; ++s) {
    const ContactPoint* p = res[s].row.point[s];
    const double sg = s == left ? 1.0 : -1.0;
    for (int k = 0; k < 2; ++k) {
      if (res[s].normal[k] <= 0.0) continue;
      // yaw moment of the forces on the rails: -Y F_x(rail) = Y F_x(wheel)
      out.yaw_moment += sg * p[k].lateral * res[s].fx[k];
      if (s == right) {
        xi_right += res[s].normal[k] * res[s].xi[k];
        n_right += res[s].normal[k];
      }
    }
  }
  out.force_left = res[left].lateral;
  out.force_right = res[right].lateral;
  out.flange_left = res[left].flange_lateral;
  out.flange_right = res[right].flange_lateral;
  const double yf = table.flange_contact_y();
  out.overlap_left = w.y - d - yf;
  out.overlap_right = -w.y - d - yf;
  out.creepage.longitudinal = n_right > 0.0 ? xi_right / n_right : 0.0;
  out.creepage.lateral = w.y_dot * inv_v - w.psi;
  const double nfl = res[left].normal[flange], nfr = res[right].normal[flange];
  out.flanging = (nfl > 0.0 || nfr > 0.0) ? (nfl >= nfr ? +1 : -1) : 0;
  if (detail) {
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 2; ++k) {
        detail->normal[s][k] = res[s].normal[k];
        detail->xi[s][k] = res[s].xi[k];
        detail->eta[s][k] = res[s].eta[k];
        detail->spin[s][k] = res[s].spin[k];
        detail->fx[s][k] = res[s].fx[k];
        detail->ft[s][k] = res[s].ft[k];
      }
    detail->row_left = res[left].row;
    detail->row_right = res[right].row;
  }
  return out;
}

}  // namespace simcar::contact
