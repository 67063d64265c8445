// One compiled stepping loop per (law, friction, zero-force rule,
// integrator), chosen once in the constructor, so that no contact branches
// on the model. The loops themselves are in integrators.hpp and
// force_loop.hpp; dispatch_{linear,hertz}_{2d,3d}.cpp instantiate them, and
// this file only calls the instantiations (it sees no loop's definition).
#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
void Simulation<D>::select_dispatch() {
  using detail::HertzLaw;
  using detail::LinearLaw;
  const auto& m = options_.model;
  const bool linear = m.law == NormalLaw::Linear;
  const bool friction = m.friction();
  const bool literal = m.rule == ZeroForceRule::Literal;
  const bool gear = options_.integrator == IntegratorKind::Gear;
  constexpr auto A = ZeroForceRule::Attractive, L = ZeroForceRule::Literal;
  constexpr auto G = IntegratorKind::Gear, W = IntegratorKind::Verlet;
  // 16 combinations, written out so each is a compiled loop of its own.
  if (linear) {
    if (friction) {
      if (literal) gear ? select<LinearLaw, true, L, G>() : select<LinearLaw, true, L, W>();
      else gear ? select<LinearLaw, true, A, G>() : select<LinearLaw, true, A, W>();
    } else {
      if (literal) gear ? select<LinearLaw, false, L, G>() : select<LinearLaw, false, L, W>();
      else gear ? select<LinearLaw, false, A, G>() : select<LinearLaw, false, A, W>();
    }
  } else {
    if (friction) {
      if (literal) gear ? select<HertzLaw, true, L, G>() : select<HertzLaw, true, L, W>();
      else gear ? select<HertzLaw, true, A, G>() : select<HertzLaw, true, A, W>();
    } else {
      if (literal) gear ? select<HertzLaw, false, L, G>() : select<HertzLaw, false, L, W>();
      else gear ? select<HertzLaw, false, A, G>() : select<HertzLaw, false, A, W>();
    }
  }
}

template void Simulation<2>::select_dispatch();
template void Simulation<3>::select_dispatch();

}  // namespace forcenet::dem
