// The choice of the compiled stepping loop, once in the constructor, so that
// no contact branches on the model: one loop per (law, friction, zero-force
// rule, integrator), every law of the list in contact_laws.hpp times the
// eight combinations of the rest, generated here rather than written out.
// dispatch_2d.cpp and dispatch_3d.cpp instantiate it, one dimension each, so
// that a build compiles the two halves of the loops in parallel (in one file
// they were the longest compile of the project).
#pragma once

#include <type_traits>

#include "contact_law.hpp"
#include "contact_laws.hpp"
#include "force_loop.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "integrators.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::select() {
  runner_ = &Simulation::run_impl<Law, Friction, Rule, Kind>;
  forces_ = &Simulation::compute_forces<Law, Friction, Rule, false>;
  recorder_ = &Simulation::compute_forces<Law, Friction, Rule, true>;
}

namespace detail {
// f(std::true_type{}) or f(std::false_type{}): a run-time flag made a
// compile-time one.
template <class F>
void with_flag(bool flag, F&& f) {
  if (flag) f(std::true_type{});
  else f(std::false_type{});
}
}  // namespace detail

template <int D>
void Simulation<D>::select_dispatch() {
  const auto& m = options_.model;
  const bool known = detail::with_law(m.law, [&](auto law) {
    using Law = decltype(law);
    detail::with_flag(m.friction(), [&](auto friction) {
      detail::with_flag(m.rule == ZeroForceRule::Literal, [&](auto literal) {
        constexpr ZeroForceRule rule = decltype(literal)::value ? ZeroForceRule::Literal : ZeroForceRule::Attractive;
        detail::with_flag(options_.integrator == IntegratorKind::Gear, [&](auto gear) {
          constexpr IntegratorKind kind = decltype(gear)::value ? IntegratorKind::Gear : IntegratorKind::Verlet;
          select<Law, decltype(friction)::value, rule, kind>();
        });
      });
    });
  });
  // validate() has refused any other law before the constructor gets here.
  if (!known) throw InputError("contact model: law = " + std::to_string(static_cast<int>(m.law)) + " is not " +
                               detail::law_names());
}

}  // namespace forcenet::dem
