// The normal force laws of the DEM, one type each, and the list that names
// them all (internal to dem/src). Everything that depends on the law reads it
// from here: the force of one contact (contact_law.hpp, for the compiled pair
// and wall loops), the stiffness the time-step bound uses and its sentence
// and the elastic energy (law_terms.hpp), the closed-form collision used to
// calibrate the damping (contact_model.cpp), the exponent the unit system is
// built from and the name and units printed (units.cpp); the compiled
// stepping loops are generated from the list (dispatch_select.hpp).
//
// A law is a struct with the members of LinearLaw below (the concept
// NormalForceLaw checks them). To add one: give it a value in NormalLaw
// (units.hpp), write its struct here and append it to `Laws`; nothing else
// names a law. tests/dem/cohesive_law.hpp defines a law of its own (a linear
// law with cohesion), which tests/dem/test_law_simulation.cpp runs through a
// whole Simulation (dispatch_select.hpp, LawDispatch) without any library
// file knowing it.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdio>
#include <numbers>
#include <string>
#include <type_traits>

#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/types.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem::detail {

// F_n = k_n x^delta + gamma_n x^nu v_n with nu = beta = delta - 1 (paper, Eq. 1).
struct LinearLaw {
  static constexpr NormalLaw id = NormalLaw::Linear;
  static constexpr const char* name = "linear";
  static constexpr const char* delta_text = "1";  // k_n is in N / m^delta
  static constexpr Real beta = 0.0;              // delta - 1: the damping exponent nu and the spring's x^beta
  // x^beta, which multiplies the elastic force's x, both dampings and the
  // tangential spring. The linear law never calls pow() or sqrt().
  static Real root(Real) noexcept { return 1.0; }
  // The elastic normal force at overlap x, given root = root(x).
  static Real elastic(Real k_n, Real x, Real root) noexcept { return k_n * x * root; }
  // Its energy, the integral of elastic() from 0 to x.
  static Real energy(Real k_n, Real x) noexcept { return 0.5 * k_n * x * x; }
  // dF/dx at the overlap of root = root(x): the stiffness of the time-step bound.
  static Real stiffness(Real k_n, Real root) noexcept { return 1.0 * k_n * root; }
  // The largest overlap and the duration of an undamped head-on collision of
  // reduced mass m at approach speed v.
  static Real collision_overlap(Real k_n, Real m, Real v) { return v * std::sqrt(m / k_n); }
  static Real collision_time(Real k_n, Real m, Real) { return std::numbers::pi * std::sqrt(m / k_n); }
  // The sentence of TimeStepBound::reason when the elastic bound decides.
  static std::string step_reason(Real k_eff, Real, Real, Real reduced, Real dt) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "linear stiffness k_n = %.4g, reduced mass %.4g of the lightest pair: omega dt <= 1 needs dt <= %.4g",
                  k_eff, reduced, dt);
    return buf;
  }
};

struct HertzLaw {
  static constexpr NormalLaw id = NormalLaw::Hertz;
  static constexpr const char* name = "hertz";
  static constexpr const char* delta_text = "1.5";
  static constexpr Real beta = 0.5;
  static Real root(Real x) noexcept { return std::sqrt(x); }
  static Real elastic(Real k_n, Real x, Real root) noexcept { return k_n * x * root; }
  static Real energy(Real k_n, Real x) noexcept { return 0.4 * k_n * x * x * std::sqrt(x); }
  static Real stiffness(Real k_n, Real root) noexcept { return 1.5 * k_n * root; }
  static Real collision_overlap(Real k_n, Real m, Real v) { return std::pow(1.25 * m * v * v / k_n, 0.4); }
  // zeta(0.5) x_max / v (units.hpp).
  static Real collision_time(Real k_n, Real m, Real v) { return zeta(0.5) * collision_overlap(k_n, m, v) / v; }
  static std::string step_reason(Real k_eff, Real x_ref, Real fraction, Real reduced, Real dt) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "Hertz stiffness 1.5 k_n x^0.5 = %.4g at the reference overlap x = %.4g (max_overlap_fraction %.3g of "
                  "the smallest diameter), reduced mass %.4g: omega dt <= 1 needs dt <= %.4g",
                  k_eff, x_ref, fraction, reduced, dt);
    return buf;
  }
};

// What the library asks of a law: the members of LinearLaw.
template <class L>
concept NormalForceLaw = requires(Real x) {
  { L::id } -> std::convertible_to<NormalLaw>;
  { L::name } -> std::convertible_to<const char*>;
  { L::delta_text } -> std::convertible_to<const char*>;
  { L::beta } -> std::convertible_to<Real>;
  { L::root(x) } -> std::same_as<Real>;
  { L::elastic(x, x, x) } -> std::same_as<Real>;
  { L::energy(x, x) } -> std::same_as<Real>;
  { L::stiffness(x, x) } -> std::same_as<Real>;
  { L::collision_overlap(x, x, x) } -> std::same_as<Real>;
  { L::collision_time(x, x, x) } -> std::same_as<Real>;
  { L::step_reason(x, x, x, x, x) } -> std::same_as<std::string>;
};

template <NormalForceLaw... L>
struct LawList {};

// Every law the DEM runs, each once.
using Laws = LawList<LinearLaw, HertzLaw>;

// f(Law{}) for the law of that id; false (and no call) when no law has it.
template <class F, class... L>
bool with_law_in(NormalLaw id, F&& f, LawList<L...>) {
  return ((L::id == id ? (f(L{}), true) : false) || ...);
}
template <class F>
bool with_law(NormalLaw id, F&& f) {
  return with_law_in(id, f, Laws{});
}

// f(Law{}) for every law, in list order.
template <class F, class... L>
void for_each_law_in(F&& f, LawList<L...>) {
  (f(L{}), ...);
}
template <class F>
void for_each_law(F&& f) {
  for_each_law_in(f, Laws{});
}

// "linear or hertz": the names of a list, for error messages.
template <class... L>
std::string law_names_in(LawList<L...>) {
  std::string out;
  std::size_t count = 0;
  ((out += (++count == 1 ? "" : count == sizeof...(L) ? " or " : ", "), out += L::name), ...);
  return out;
}
inline std::string law_names() { return law_names_in(Laws{}); }

// InputError "WHO: law = N is not linear or hertz" unless a law of the list has this id.
template <class List>
void require_law_in(NormalLaw id, const std::string& who, List list) {
  if (!with_law_in(id, [](auto) {}, list))
    throw InputError(who + ": law = " + std::to_string(static_cast<int>(id)) + " is not " + law_names_in(list));
}
inline void require_law(NormalLaw id, const std::string& who) { require_law_in(id, who, Laws{}); }

// validate(ContactModel) without the law: every other field (contact_model.cpp).
// A simulation whose law comes from another list (dispatch_select.hpp) checks
// the law against that list and the rest here.
void validate_parameters(const ContactModel& model);

}  // namespace forcenet::dem::detail
