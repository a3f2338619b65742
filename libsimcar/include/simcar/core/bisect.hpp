#pragma once
/// \file bisect.hpp
/// The bisection every search of simcar uses (the measure limits of run/study.hpp, the
/// envelope's criterion searches and its Part 213 allowances, run/envelope.hpp).

#include <cmath>
#include <utility>

namespace simcar {

/// Halves [lo, hi] (either order) while it is wider than `tol` and at most `max_halvings`
/// times: the midpoint replaces `lo` where `on_lo_side(mid)` is true, `hi` otherwise. The
/// caller has probed both ends (the predicate holds at lo and not at hi); returns the final
/// (lo, hi). The count bounds the search even where `tol` is below the doubles' spacing.
template <class OnLoSide>
std::pair<double, double> bisect(double lo, double hi, double tol, OnLoSide&& on_lo_side, int max_halvings = 200) {
  for (int n = 0; std::fabs(hi - lo) > tol && n < max_halvings; ++n) {
    const double mid = 0.5 * (lo + hi);
    if (on_lo_side(mid))
      lo = mid;
    else
      hi = mid;
  }
  return {lo, hi};
}

/// A search's tolerance bounded below by its range's scale (1e-9 of the larger end, at least
/// 1e-9), so that a tolerance of 0 still ends.
inline double bisect_tolerance(double tol, double from, double to) {
  const double floor = 1e-9 * std::fmax(std::fmax(std::fabs(from), std::fabs(to)), 1.0);
  return std::fmax(tol, floor);
}

}  // namespace simcar
