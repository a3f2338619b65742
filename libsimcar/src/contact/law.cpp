// The profile-based wheel/rail law (contact/law.hpp).
#include "simcar/contact/law.hpp"

#include <algorithm>
#include <cmath>

#include "simcar/core/error.hpp"
#include "simcar/core/math.hpp"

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
  // the flange's overlap (the derailment measures' climb) is counted from where it first touches
  if (!std::isfinite(table->flange_contact_y()))
    throw InputError(table->wheel_source(), "the wheel's flange does not touch the rail within the contact table's "
                                            "reach (a wheel profile without a flange, or a gauge too wide for the "
                                            "table): the profile law needs a flange");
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
  const double alone = cube_root(q * q);  // D - g_i with slot i alone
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
    d = p[j].gap + alone * cube_root(share * share);  // d_lo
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

// Rate of the flange slot's outward lateral force F = N_f (sin(angle_f) - s tau_f cos(angle_f))
// with the side's own shift x, at a load split found by split_load (approach D): the implicit
// derivative of sum c_k (D - g_k)^(3/2) = V in x through the gaps g_k(x) and the angles
// (e_k = cos + s tau_k sin; the Hertz constants, tau and the creep forces held), which gives
// D' = (sum 1.5 c_k sqrt(x_k) g_k' - sum rho_k e_k' x_k^(3/2)) / sum 1.5 c_k sqrt(x_k), x_k = D - g_k,
// rho_k = (cos/approach_k)^(3/2), N_k = rho_k x_k^(3/2), dN_k = 1.5 rho_k sqrt(x_k) (D' - g_k'),
// and dF = dN_f (sin - s tau cos) + N_f (cos + s tau sin) angle_f'. With the flange slot alone
// it is V angle_f' / cos^2(angle_f - atan(s tau_f)), the rate of Nadal's V tan(angle - atan tau).
// The Newton steps of the rail's give use it (solve_side in wheelset_forces) until secant steps,
// which need no estimate, take over.
double flange_force_rate(const Slots& sl, const double* tau, double s, double floor, double approach,
                         const double* gap_rate, const double* angle_rate) {
  const ContactPoint* p = sl.p;
  double num = 0.0, den = 0.0, rho[2] = {0, 0}, xs[2] = {0, 0}, sx[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const double x = approach - p[k].gap;
    if (!(x > 0.0)) continue;
    sx[k] = std::sqrt(x);
    const double ca = sl.cos[k], sa = sl.sin[k];
    const double e_raw = ca + s * tau[k] * sa;
    const double e = std::max(e_raw, floor);
    const double de = e_raw > floor ? (-sa + s * tau[k] * ca) * angle_rate[k] : 0.0;
    const double r = ca / p[k].approach_coef;
    rho[k] = r * std::sqrt(r);
    xs[k] = x;
    const double w = 1.5 * rho[k] * e * sx[k];
    num += w * gap_rate[k] - rho[k] * de * x * sx[k];
    den += w;
  }
  if (!(den > 0.0) || !(xs[flange] > 0.0)) return 0.0;
  const double d_rate = num / den;
  const double n_f = rho[flange] * xs[flange] * sx[flange];
  const double dn_f = 1.5 * rho[flange] * sx[flange] * (d_rate - gap_rate[flange]);
  const double tf = s * tau[flange];
  return dn_f * (sl.sin[flange] - tf * sl.cos[flange]) + n_f * (sl.cos[flange] + tf * sl.sin[flange]) * angle_rate[flange];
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
  double slope = 1;                         // dyc/dy at q, over one table step (load_side)
  double local_slope = 1;                   // dyc/dy of the map itself at q (load_side)
  ContactTable::SlotSlopes cell;  // the slots' rates per inch of yc there (load_side)
  double approach = std::numeric_limits<double>::quiet_NaN();        // the first pass's approach
  double split_approach = std::numeric_limits<double>::quiet_NaN();  // the second pass's (creep_side)
  double tau[2] = {0, 0};  // the tangential-to-normal ratios the second pass split with (creep_side)
  double normal[2] = {0, 0};
  double n13[2] = {0, 0};  // normal^(1/3)
  double xi[2] = {0, 0}, eta[2] = {0, 0}, spin[2] = {0, 0}, fx[2] = {0, 0}, ft[2] = {0, 0};
  double lateral = 0;         // on the rail, + left
  double flange_lateral = 0;  // of the flange slot, on the rail, outward
};

void load_side(const ProfileLaw& law, int side, double q, double load, SideResult& r) {
  law.table->lookup(law.table->rail_level_shift(q, &r.local_slope), static_cast<Side>(side), r.row, r.cell);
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

// A wheel's rolling radius: its slots' radii weighted by their normal loads; `unloaded` where
// neither carries load.
double rolling_radius(const SideResult& r, int side, double unloaded) {
  const ContactPoint* p = r.row.point[side];
  const double sum = r.normal[0] + r.normal[1];
  return sum > 0.0 ? (r.normal[0] * p[0].radius + r.normal[1] * p[1].radius) / sum : unloaded;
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
  r.split_approach = r.approach;
  r.tau[0] = tau[0];
  r.tau[1] = tau[1];
  split_load(sl, load, tau, s, law.params.equilibrium_floor, r.normal, r.n13, &r.split_approach);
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

// d flange_lateral / dx of a side evaluated by load_side and creep_side (x its own shift), the
// estimate of flange_force_rate; 0 where the flange slot carries nothing. Per inch of x,
// d/dx = s (dyc/dy) d/dyc, with the map's own slope at q (the rows' rates hold between its nodes).
double flange_rate(const ProfileLaw& law, int side, const SideResult& r) {
  if (!(r.normal[flange] > 0.0)) return 0.0;
  const double s = side == left ? 1.0 : -1.0;
  double gap_rate[2], angle_rate[2];
  for (int k = 0; k < 2; ++k) {
    gap_rate[k] = s * r.local_slope * r.cell.gap[k];
    angle_rate[k] = s * r.local_slope * r.cell.angle[k];
  }
  const Slots sl(r.row.point[side], r.cos, r.sin);
  return flange_force_rate(sl, r.tau, s, law.params.equilibrium_floor, r.split_approach, gap_rate, angle_rate);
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
    rbar[s] = rolling_radius(rigid[s], s, primary(rigid[s].row, static_cast<Side>(s)).radius);
  }
  const double inv_v = 1.0 / w.speed;
  const Kinematics kin{2.0 / (rbar[0] + rbar[1]), w.y_dot * inv_v, w.psi, w.psi_dot * inv_v};

  // the flanged rail gives way laterally: its table shift is q = q0 - F_flange(q)/K, the root
  // of h(q) = q - q0 + F_flange(q)/K in the side's own shift (+ toward its rail). The root lies
  // in [q0 - 4 V/K, q0]: h(q0) = F/K >= 0, and h(q0 - 4 V/K) <= 0 since a flange's L/V stays
  // below tan(75.96 deg) = 4. From the rigid position (or, on the second pass, the first
  // pass's root, with the first pass's last rate): Newton steps, with the estimated rate of the
  // flange force (flange_force_rate) until two points 0.005 in apart or closer both have the
  // flange pushing, secant steps from then on (h is smooth within a cell of the
  // piecewise-linear table, and the estimate, which holds the creep forces, is 20-30 % off).
  // A first step back past y_f, where the flange first touches, stops at y_f: the flange force
  // rises from 0 within a few thousandths of an inch there, so the root lies near it. A step
  // that leaves the bracket of the points seen is replaced by regula falsi (or, with one end
  // not yet evaluated, by x - h(x), since h' >= 1 where the flange force does not fall; by
  // halving if that leaves it too). Until |h| < 1e-10 in. Counted on the profile-law sample
  // run: 4.85 evaluations a solve, against 6.73 by regula falsi (Anderson-Bjorck) from the
  // bracket [q0 - h(q0), q0] before. Where the flange force falls (the limit point of the
  // quasi-static rail, docs/contact.md) h has more than one root in the bracket and the steps
  // settle on one of them. Returns the root (the side's own shift); NaN when the rail does not
  // give way. `r` is left at the root; `rate`: in, h' at `start` (second pass); out, at the root.
  auto solve_side = [&](int s, const Kinematics& k, SideResult& r, double start, double& rate) {
    const double sg = s == left ? 1.0 : -1.0;  // the side's outward direction in y
    const double qs0 = sg * q0[s];             // the side's own shift, + toward its rail
    const double k_rail = prm.rail_lateral_stiffness;
    const double y_f = table.flange_contact_y();  // in the side's own shift
    r = rigid[s];
    creep_side(law, s, load[s], k, r);
    if (!(k_rail > 0.0 && r.flange_lateral > 0.0 && load[s] > 0.0)) return std::nan("");
    const auto estimated_rate = [&] { return 1.0 + flange_rate(law, s, r) / k_rail; };  // h' at r's point
    double at = qs0;  // where r was evaluated last
    const auto h = [&](double x) {
      load_side(law, s, sg * x, load[s], r);
      creep_side(law, s, load[s], k, r);
      at = x;
      return x - qs0 + r.flange_lateral / k_rail;
    };
    double x = qs0, hx = r.flange_lateral / k_rail;
    bool pressed = true;  // the flange pushes its rail at x
    if (std::isfinite(start)) {
      x = std::min(start, qs0);
      hx = h(x);
      pressed = r.flange_lateral > 0.0;
    } else {
      rate = estimated_rate();
    }
    double a = qs0 - 4.0 * load[s] / k_rail, b = qs0;  // h(a) <= 0 <= h(b)
    double ha = std::nan(""), hb = std::nan("");         // NaN: not evaluated
    if (hx > 0.0) b = x, hb = hx; else a = x, ha = hx;
    for (int it = 0; it < 60 && std::fabs(hx) >= 1e-10 && b - a > 1e-12; ++it) {
      double xn = rate > 0.0 ? x - hx / rate : a;
      if (it == 0 && xn < y_f && y_f < x) xn = y_f;
      if (!(xn > a && xn < b)) {
        if (std::isfinite(ha) && std::isfinite(hb)) xn = (a * hb - b * ha) / (hb - ha);
        else xn = x - hx;  // h' >= 1 where the flange force does not fall
        if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
      }
      const bool was_pressed = pressed;
      const double hn = h(xn);
      pressed = r.flange_lateral > 0.0;
      const double secant = (hn - hx) / (xn - x);
      rate = was_pressed && pressed && std::fabs(xn - x) < 5e-3 && secant > 0.0 ? secant : estimated_rate();
      if (hn > 0.0) b = xn, hb = hn; else a = xn, ha = hn;
      x = xn;
      hx = hn;
    }
    if (at != x) h(x);
    return x;
  };
  SideResult res[2];
  double root[2], rate[2] = {1.0, 1.0};
  bool gave = false;
  for (int s = 0; s < 2; ++s) {
    root[s] = solve_side(s, kin, res[s], std::nan(""), rate[s]);
    gave = gave || std::isfinite(root[s]);
  }
  if (gave) {
    // a rail gave way: the contacts moved from the rigid positions omega was taken at, so
    // omega once more from the load-weighted radii of the contacts found (one correction, no
    // iteration: the result stays a continuous function of the state), and both sides again
    double rb[2];
    for (int s = 0; s < 2; ++s) rb[s] = rolling_radius(res[s], s, rbar[s]);
    const Kinematics kin2{2.0 / (rb[0] + rb[1]), kin.y_dot_over_v, kin.psi, kin.psi_dot_over_v};
    for (int s = 0; s < 2; ++s) solve_side(s, kin2, res[s], root[s], rate[s]);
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
