// The DEM's state: construction and its checks, particles, the quantities a
// caller reads (energies, momentum, volumes), and run(), which prepares the
// first step and then hands over to the compiled loop that the constructor
// chose (dispatch_select.hpp). Where the rest lives:
//   contact_laws.hpp                                     the normal force laws, listed once
//   force_loop.hpp, contact_law.hpp, wall_contacts.hpp  the forces (the hot loop)
//   integrators.hpp                                      Gear and velocity Verlet
//   neighbour_list.cpp                                   the Verlet list over cells
//   walls.cpp                                            wall motion, near-wall list
//   startup_checks.cpp                                   time-step bound, initial state
//   snapshot.cpp, checkpoint.cpp                         the network now; save/restore
#include "forcenet/dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "contact_laws.hpp"
#include "forcenet/error.hpp"
#include "message_format.hpp"
#include "pair_sweep.hpp"

namespace forcenet::dem {

std::string integrator_name(IntegratorKind kind) { return kind == IntegratorKind::Gear ? "gear" : "verlet"; }

IntegratorKind parse_integrator(const std::string& name) {
  if (name == "gear") return IntegratorKind::Gear;
  if (name == "verlet") return IntegratorKind::Verlet;
  throw InputError("unknown integrator '" + name + "' (expected gear or verlet)");
}

using detail::number;
using detail::point;

template <int D>
Simulation<D>::Simulation(const SimulationOptions& options, const std::array<Real, 3>& lo,
                          const std::array<Real, 3>& hi)
    : options_(options) {
  validate(options_.model);
  const auto& o = options_;
  if (o.integrator != IntegratorKind::Gear && o.integrator != IntegratorKind::Verlet)
    throw InputError("integrator = " + std::to_string(static_cast<int>(o.integrator)) + " is not gear or verlet");
  if (!std::isfinite(o.dt) || !(o.dt > 0)) throw InputError("time step dt = " + number(o.dt) + " tau_c must be finite and > 0");
  if (!std::isfinite(o.skin) || !(o.skin > 0))
    throw InputError("neighbour skin = " + number(o.skin) + " d_ave must be finite and > 0");
  if (!(o.max_overlap_fraction > 0) || !(o.max_overlap_fraction < 1))
    throw InputError("max_overlap_fraction = " + number(o.max_overlap_fraction) + " must lie in (0, 1)");
  if (!(o.max_kinetic_energy_per_particle > 0))
    throw InputError("max_kinetic_energy_per_particle = " + number(o.max_kinetic_energy_per_particle) + " must be > 0");
  if (!std::isfinite(o.damping_limit) || o.damping_limit < 0)
    throw InputError("damping_limit = " + number(o.damping_limit) + " must be finite and >= 0 (0: no cap)");
  if (o.threads < 1 || o.threads > kMaxThreads)
    throw InputError("threads = " + std::to_string(o.threads) + " must lie in [1, " + std::to_string(kMaxThreads) + "]");
  if (o.check_interval == 0) throw InputError("check_interval = 0 steps; must be at least 1");
  if (!(o.initial_overlap_tolerance >= 0) || !(o.initial_overlap_tolerance <= o.max_overlap_fraction))
    throw InputError("initial_overlap_tolerance = " + number(o.initial_overlap_tolerance) +
                     " must lie in [0, max_overlap_fraction = " + number(o.max_overlap_fraction) + "]");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(o.gravity[static_cast<std::size_t>(a)]))
      throw InputError(std::string("gravity ") + "xyz"[a] + " = " + number(o.gravity[static_cast<std::size_t>(a)]) +
                       " must be finite");
  for (int a = 0; a < D; ++a) {
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || !(hi[a] > lo[a]))
      throw InputError(std::string("box: axis ") + "xyz"[a] + " from " + number(lo[a]) + " to " + number(hi[a]) +
                       "; the side must be finite and > 0");
    lo_[a] = lo[a];
    hi_[a] = hi[a];
  }
  walls_ = o.walls & ((1u << (2 * D)) - 1u);
  select_dispatch();
}

template <int D>
std::uint32_t Simulation<D>::add_particle(const V& position, const V& velocity, Real radius, Real mass, Real inertia,
                                          const S& spin) {
  if (prepared_) throw Error("add_particle: particles can only be added before the first step");
  const std::string who = "particle " + std::to_string(radius_.size());
  if (radius_.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(who + ": too many particles (indices are 32-bit)");
  if (!position.allFinite()) throw InputError(who + ": position " + point<D>(position) + " must be finite");
  if (!velocity.allFinite()) throw InputError(who + ": velocity " + point<D>(velocity) + " must be finite");
  if (!spin.allFinite()) throw InputError(who + ": angular velocity must be finite");
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError(who + ": radius " + number(radius) + " must be finite and > 0");
  if (!(mass > 0) || !std::isfinite(mass)) throw InputError(who + ": mass " + number(mass) + " must be finite and > 0");
  if (!(inertia > 0) || !std::isfinite(inertia))
    throw InputError(who + ": moment of inertia " + number(inertia) + " must be finite and > 0");
  const auto index = static_cast<std::uint32_t>(radius_.size());
  radius_.push_back(radius);
  mass_.push_back(mass);
  inv_mass_.push_back(1.0 / mass);
  inv_inertia_.push_back(1.0 / inertia);
  // The same expression as load_state() uses, so a resumed run has the same bits.
  lever_.push_back(radius * radius * inv_inertia_.back());
  x_.push_back(position);
  v_.push_back(velocity);
  f_.push_back(V::Zero());
  acc_.push_back(V::Zero());
  const Real dt = options_.dt;
  d1_.push_back(velocity * dt);
  d2_.push_back(V::Zero());
  d3_.push_back(V::Zero());
  d4_.push_back(V::Zero());
  const S w = options_.model.friction() ? spin : S::Zero();
  w_.push_back(w);
  torque_.push_back(S::Zero());
  wacc_.push_back(S::Zero());
  s1_.push_back(w * dt);
  s2_.push_back(S::Zero());
  s3_.push_back(S::Zero());
  s4_.push_back(S::Zero());
  return index;
}

template <int D>
Real Simulation<D>::box_volume() const {
  Real v = 1;
  for (int a = 0; a < D; ++a) v *= hi_[a] - lo_[a];
  return v;
}

template <int D>
Real Simulation<D>::particle_volume() const {
  Real v = 0;
  for (Real r : radius_) v += D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

template <int D>
typename Simulation<D>::V Simulation<D>::velocity(std::size_t p) const {
  return v_[p];
}

template <int D>
typename Simulation<D>::S Simulation<D>::spin(std::size_t p) const {
  return w_[p];
}

template <int D>
Real Simulation<D>::kinetic_energy() const {
  Real e = 0;
  for (std::size_t p = 0; p < radius_.size(); ++p) e += mass_[p] * v_[p].squaredNorm();
  if (options_.model.friction())
    for (std::size_t p = 0; p < radius_.size(); ++p) e += w_[p].squaredNorm() / inv_inertia_[p];
  return 0.5 * e;
}

template <int D>
Real Simulation<D>::kinetic_energy(std::size_t p) const {
  Real e = mass_[p] * v_[p].squaredNorm();
  if (options_.model.friction()) e += w_[p].squaredNorm() / inv_inertia_[p];
  return 0.5 * e;
}

template <int D>
typename Simulation<D>::V Simulation<D>::momentum() const {
  V m = V::Zero();
  for (std::size_t p = 0; p < radius_.size(); ++p) m += mass_[p] * v_[p];
  return m;
}

template <int D>
Real Simulation<D>::potential_energy() const {
  Real e = 0;
  detail::with_law(options_.model.law, [&](auto law) { e = potential_energy_of<decltype(law)>(); });
  return e;
}

template <int D>
template <class Law>
Real Simulation<D>::potential_energy_of() const {
  const auto& m = options_.model;
  auto normal = [&](Real x) { return Law::energy(m.k_n, x); };
  Real e = 0;
  detail::for_touching_pairs<D>(x_, radius_, [&](std::uint32_t i, std::uint32_t j, Real d2) {
    e += normal(radius_[i] + radius_[j] - std::sqrt(d2));
  });
  const std::size_t n = radius_.size();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const Real overlap = radius_[p] - ((w & 1) ? hi_[a] - x_[p][a] : x_[p][a] - lo_[a]);
      if (overlap <= 0) continue;
      e += normal(overlap);
      if (m.friction() && !wall_xi_.empty()) {
        const V& xi = wall_xi_[p * 2 * D + static_cast<std::size_t>(w)];
        e += 0.5 * m.k_t * Law::root(overlap) * xi.squaredNorm();
      }
    }
  if (m.friction())
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const Real dij = radius_[i] + radius_[j];
      const Real r2 = (x_[i] - x_[j]).squaredNorm();
      if (r2 >= dij * dij) continue;
      const Real overlap = dij - std::sqrt(r2);
      e += 0.5 * m.k_t * Law::root(overlap) * xi_[k].squaredNorm();
    }
  return e;
}

template <int D>
void Simulation<D>::prepare() {
  validate_initial_state();
  radius_max_ = *std::max_element(radius_.begin(), radius_.end());
  const auto& m = options_.model;
  const auto& o = options_;
  build_neighbours();
  (this->*forces_)(0.0);
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(o.gravity.data()).template head<D>();
  const Real h2 = 0.5 * o.dt * o.dt;
  for (std::size_t p = 0; p < radius_.size(); ++p) {
    acc_[p] = f_[p] * inv_mass_[p] + g;
    d2_[p] = acc_[p] * h2;
    if (m.friction()) {
      wacc_[p] = torque_[p] * inv_inertia_[p];
      s2_[p] = wacc_[p] * h2;
    }
  }
  prepared_ = true;
}

template <int D>
void Simulation<D>::run(std::uint64_t steps) {
  if (!prepared_) prepare();
  if (options_.threads > 1) {
    // The stepping loop's parallel phases run in an arena of this many
    // threads (a fresh one per call: a Simulation stays a plain copyable value).
    // More threads than TBB's pool allows (its default: the cores) get the
    // pool raised for the call, not capped: the count is the user's choice.
    std::optional<tbb::global_control> pool;
    if (options_.threads > tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))
      pool.emplace(tbb::global_control::max_allowed_parallelism, options_.threads);
    tbb::task_arena arena(static_cast<int>(options_.threads));
    arena.execute([&] { (this->*runner_)(steps); });
  } else {
    (this->*runner_)(steps);
  }
  check_health("end of run");
}

template <int D>
void Simulation<D>::blow_up(const std::string& why) const {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "the simulation blew up at step %llu (t = %.6g tau_c): %s; dt = %.4g tau_c is probably too "
                "large for this state, try dt = %.4g%s",
                static_cast<unsigned long long>(step_), time(), why.c_str(), options_.dt, 0.5 * options_.dt,
                options_.integrator == IntegratorKind::Gear
                    ? " (Gear's predictor-corrector is stable only for omega dt < ~0.3 and damping rate * dt < ~0.28, "
                      "summed over a particle's contacts; velocity Verlet tolerates several times more. Where the "
                      "damping limit acts it caps the rate at damping_limit / dt, which a smaller dt does not lower: "
                      "a damping limit of 0.05 is measured stable)"
                    : "");
  throw Error(buf);
}

template <int D>
void Simulation<D>::check_health(const char*) const {
  const Real ke = kinetic_energy();
  if (!std::isfinite(ke)) blow_up("the kinetic energy is not finite");
  for (const V& x : x_)
    if (!x.allFinite()) blow_up("a position is not finite");
  const Real per = ke / static_cast<Real>(radius_.size());
  if (worst_overlap_ > options_.max_overlap_fraction) {
    // A packing at rest whose overlap still grows is squeezed, not unstable:
    // measured, a disk locked in a box corner by wall friction mu >= 1 trips
    // the limit at 3e-10 per particle, heated (unstable) packings at 0.03-0.1
    // (docs/sensitivity.md, mu-1 and gear). A smaller dt cannot help the first.
    constexpr Real kAtRest = 1e-6;  // kinetic energy per particle, m d_ave^2 / tau_c^2
    char buf[768];
    if (per < kAtRest) {
      std::snprintf(buf, sizeof buf,
                    "a contact was squeezed to %.3g of its contact distance (limit %.3g) at step %llu (t = %.6g tau_c) "
                    "while the packing was at rest (kinetic energy per particle %.2g): an overload, not an unstable "
                    "step, so a smaller dt will not help; the usual cause is a particle wedged in a corner of the "
                    "box, which wall friction mu >= 1 locks so that the walls squeeze it without limit (turn wall "
                    "friction off or stop at a lower density)",
                    worst_overlap_, options_.max_overlap_fraction, static_cast<unsigned long long>(step_), time(),
                    per);
      throw Error(buf);
    }
    std::snprintf(buf, sizeof buf, "an overlap reached %.3g of the contact distance (limit %.3g)", worst_overlap_,
                  options_.max_overlap_fraction);
    blow_up(buf);
  }
  if (per > options_.max_kinetic_energy_per_particle) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the kinetic energy per particle reached %.3g (limit %.3g)", per,
                  options_.max_kinetic_energy_per_particle);
    blow_up(buf);
  }
  const_cast<Simulation*>(this)->worst_overlap_ = 0;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace forcenet::dem
