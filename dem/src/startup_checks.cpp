// Start-up checks (docs/dem.md, "Input validation"): the time-step bound of
// the contact model (computed for the model's law in law_terms.hpp) and the
// initial state a run may start from.
#include <cmath>
#include <cstdio>

#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "message_format.hpp"
#include "pair_sweep.hpp"

namespace forcenet::dem {

using detail::number;
using detail::point;
using detail::wall_name;

template <int D>
TimeStepBound Simulation<D>::time_step_bound() const {
  if (bodies_.radius.empty()) throw InputError("the simulation has no particles");
  return (this->*step_bound_)();
}

template <int D>
void Simulation<D>::validate_initial_state() const {
  if (bodies_.radius.empty()) throw InputError("the simulation has no particles");
  const auto& o = options_;
  const TimeStepBound b = time_step_bound();
  if (b.omega * o.dt > 1.0 || b.damping_rate * o.dt > 2.0) {
    char buf[768];
    std::snprintf(buf, sizeof buf, "dt = %.4g tau_c is above the stability bound %.4g tau_c of this contact model (%s)",
                  o.dt, b.dt_max, b.reason.c_str());
    throw InputError(buf);
  }
  const Real tol = o.initial_overlap_tolerance;
  const std::size_t n = bodies_.radius.size();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? walls_.hi[a] - motion_.x[p][a] : motion_.x[p][a] - walls_.lo[a];
      const std::string who = "particle " + std::to_string(p) + " at " + point<D>(motion_.x[p]);
      if (!(dist > 0))
        throw InputError(who + " is outside the box: its centre is beyond the wall " + wall_name(w) + " at " +
                         number(upper ? walls_.hi[a] : walls_.lo[a]));
      const Real overlap = bodies_.radius[p] - dist;
      if (overlap > tol * 2 * bodies_.radius[p])
        throw InputError(who + " crosses the wall " + wall_name(w) + ": overlap " + number(overlap) + " is " +
                         number(overlap / (2 * bodies_.radius[p])) + " of its diameter, above initial_overlap_tolerance " +
                         number(tol));
    }
  std::size_t bad = 0;
  std::uint32_t bi = 0, bj = 0;
  Real worst = -1;
  detail::for_touching_pairs<D>(motion_.x, bodies_.radius, [&](std::uint32_t i, std::uint32_t j, Real d2) {
    const Real dij = bodies_.radius[i] + bodies_.radius[j];
    const Real fraction = (dij - std::sqrt(d2)) / dij;
    if (!(fraction > tol)) return;
    ++bad;
    if (fraction > worst || (fraction == worst && (i < bi || (i == bi && j < bj)))) {
      worst = fraction;
      bi = i;
      bj = j;
    }
  });
  if (bad > 0) {
    const Real dij = bodies_.radius[bi] + bodies_.radius[bj];
    throw InputError("particles " + std::to_string(bi) + " and " + std::to_string(bj) + " overlap by " +
                     number(worst * dij) + " = " + number(worst) + " of their contact distance " + number(dij) +
                     ", above initial_overlap_tolerance " + number(tol) +
                     (bad > 1 ? " (the worst of " + std::to_string(bad) + " such pairs)" : std::string()));
  }
}

template TimeStepBound Simulation<2>::time_step_bound() const;
template TimeStepBound Simulation<3>::time_step_bound() const;
template void Simulation<2>::validate_initial_state() const;
template void Simulation<3>::validate_initial_state() const;

}  // namespace forcenet::dem
