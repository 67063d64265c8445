// The choice of the compiled stepping loop, once in the constructor, so that
// no contact branches on the model: one loop per (law, friction, zero-force
// rule, integrator), every law of a list times the eight combinations of the
// rest, generated here rather than written out. The choice also takes the
// law's terms outside the loops (law_terms.hpp: the elastic energy, the
// time-step bound). dispatch_2d.cpp and dispatch_3d.cpp instantiate it for
// the library's list (contact_laws.hpp, `Laws`), one dimension each, so that
// a build compiles the two halves of the loops in parallel (in one file they
// were the longest compile of the project).
//
// Internal hook, not public API: LawDispatch<D, List>::make builds a
// Simulation whose law is any of List, so a test can run a whole simulation
// under a law it defines itself (tests/dem/test_law_simulation.cpp) with no
// library file naming that law. Including this header compiles the stepping
// loops for every law of List in the including file.
#pragma once

#include <array>
#include <type_traits>

#include "contact_law.hpp"
#include "contact_laws.hpp"
#include "force_loop.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "integrators.hpp"
#include "law_terms.hpp"
#include "threaded_step.hpp"

namespace forcenet::dem {

namespace detail {

// f(std::true_type{}) or f(std::false_type{}): a run-time flag made a
// compile-time one.
template <class F>
void with_flag(bool flag, F&& f) {
  if (flag) f(std::true_type{});
  else f(std::false_type{});
}

template <int D, class List>
struct LawDispatch {
  using Sim = Simulation<D>;

  // A simulation as the public constructor makes it, but whose model's law
  // may be any of List: InputError "contact model: law = N is not ..." (the
  // names of List) for another, then every other check of the constructor.
  static Sim make(const SimulationOptions& options, const std::array<Real, 3>& lo, const std::array<Real, 3>& hi) {
    require_law_in(options.model.law, "contact model", List{});
    Sim sim(options, lo, hi, typename Sim::LawUnchecked{});
    select(sim);
    return sim;
  }

  // Points sim's loops and law terms at the copies of its model.
  static void select(Sim& sim) {
    const auto& m = sim.options_.model;
    const IntegratorKind integrator = sim.options_.integrator;
    const bool known = with_law_in(
        m.law,
        [&](auto law) {
          using Law = decltype(law);
          with_flag(m.friction(), [&](auto friction) {
            with_flag(m.rule == ZeroForceRule::Literal, [&](auto literal) {
              constexpr ZeroForceRule rule =
                  decltype(literal)::value ? ZeroForceRule::Literal : ZeroForceRule::Attractive;
              with_flag(integrator == IntegratorKind::Gear, [&](auto gear) {
                constexpr IntegratorKind kind = decltype(gear)::value ? IntegratorKind::Gear : IntegratorKind::Verlet;
                set<Law, decltype(friction)::value, rule, kind>(sim);
              });
            });
          });
        },
        List{});
    // The constructors have refused any other law before this.
    if (!known) require_law_in(m.law, "contact model", List{});
  }

 private:
  template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
  static void set(Sim& sim) {
    sim.runner_ = &Sim::template run_impl<Law, Friction, Rule, Kind>;
    sim.forces_ = &Sim::template compute_forces<Law, Friction, Rule, false>;
    sim.recorder_ = &Sim::template compute_forces<Law, Friction, Rule, true>;
    sim.potential_ = &Sim::template potential_energy_of<Law>;
    sim.step_bound_ = &Sim::template time_step_bound_of<Law>;
  }
};

}  // namespace detail

template <int D>
void Simulation<D>::select_dispatch() {
  detail::LawDispatch<D, detail::Laws>::select(*this);
}

}  // namespace forcenet::dem
