// The definition of Simulation<D>::select<...>() and a macro that explicitly
// instantiates the eight stepping loops of one contact law and dimension.
// The 32 loops are spread over four files (dispatch_{linear,hertz}_{2d,3d}.cpp)
// so that a build compiles them in parallel: in one file they were the
// longest compile of the project (36 s optimised, 180 s under ASan).
#pragma once

#include "contact_law.hpp"
#include "force_loop.hpp"
#include "forcenet/dem/simulation.hpp"
#include "integrators.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::select() {
  runner_ = &Simulation::run_impl<Law, Friction, Rule, Kind>;
  forces_ = &Simulation::compute_forces<Law, Friction, Rule, false>;
  recorder_ = &Simulation::compute_forces<Law, Friction, Rule, true>;
}

}  // namespace forcenet::dem

#define FORCENET_DEM_SELECT_ONE(D, LAW, FRICTION, RULE, KIND) \
  template void Simulation<D>::select<LAW, FRICTION, ZeroForceRule::RULE, IntegratorKind::KIND>();
#define FORCENET_DEM_SELECT_LAW(D, LAW)                         \
  FORCENET_DEM_SELECT_ONE(D, LAW, true, Literal, Gear)          \
  FORCENET_DEM_SELECT_ONE(D, LAW, true, Literal, Verlet)        \
  FORCENET_DEM_SELECT_ONE(D, LAW, true, Attractive, Gear)       \
  FORCENET_DEM_SELECT_ONE(D, LAW, true, Attractive, Verlet)     \
  FORCENET_DEM_SELECT_ONE(D, LAW, false, Literal, Gear)         \
  FORCENET_DEM_SELECT_ONE(D, LAW, false, Literal, Verlet)       \
  FORCENET_DEM_SELECT_ONE(D, LAW, false, Attractive, Gear)      \
  FORCENET_DEM_SELECT_ONE(D, LAW, false, Attractive, Verlet)
