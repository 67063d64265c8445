// The DEM's state: construction and its checks, particles, the quantities a
// caller reads (energies, momentum, volumes), and run(), which prepares the
// first step and then hands over to the compiled loop that the constructor
// chose (dispatch_select.hpp). The state itself is five structs declared in
// simulation.hpp (Walls, Bodies, Motion, NeighbourList, NearWallList). Where
// the rest lives:
//   contact_laws.hpp                                     the normal force laws, listed once
//   dispatch_select.hpp, dispatch_2d/3d.cpp             the choice of the loops from a law list
//   force_loop.hpp, contact_law.hpp, wall_contacts.hpp  the forces (the hot loop)
//   integrators.hpp                                      Gear and velocity Verlet
//   law_terms.hpp                                        elastic energy, time-step bound of a law
//   neighbour_list.cpp                                   the Verlet list over cells
//   walls.cpp                                            wall motion, near-wall list
//   startup_checks.cpp                                   the initial state
//   snapshot.cpp                                         the network now
//   checkpoint.cpp                                       save/restore, each struct its part
#include "forcenet/dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>


#include "contact_laws.hpp"
#include "forcenet/error.hpp"
#include "message_format.hpp"

namespace forcenet::dem {

std::string integrator_name(IntegratorKind kind) { return kind == IntegratorKind::Gear ? "gear" : "verlet"; }

IntegratorKind parse_integrator(const std::string& name) {
  if (name == "gear") return IntegratorKind::Gear;
  if (name == "verlet") return IntegratorKind::Verlet;
  throw InputError("unknown integrator '" + name + "' (expected gear or verlet)");
}

using detail::number;
using detail::point;

namespace {
// The options, once their law is one of the library's. Checked before the
// rest, as validate() does, so a model with a bad law and other bad fields
// is refused for its law.
const SimulationOptions& library_law(const SimulationOptions& options) {
  detail::require_law(options.model.law, "contact model");
  return options;
}
}  // namespace

template <int D>
Simulation<D>::Simulation(const SimulationOptions& options, const std::array<Real, 3>& lo,
                          const std::array<Real, 3>& hi)
    : Simulation(library_law(options), lo, hi, LawUnchecked{}) {
  select_dispatch();
}

template <int D>
Simulation<D>::Simulation(const SimulationOptions& options, const std::array<Real, 3>& lo,
                          const std::array<Real, 3>& hi, LawUnchecked)
    : options_(options) {
  detail::validate_parameters(options_.model);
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
  if (o.wall_model) {
    const ContactModel& w = *o.wall_model;
    if (w.law != o.model.law || w.rule != o.model.rule)
      throw InputError("wall model: law " + law_name(w.law) + ", zero-force rule " + rule_name(w.rule) +
                       " must be the particles' (" + law_name(o.model.law) + ", " + rule_name(o.model.rule) + ")");
    try {
      detail::validate_parameters(w);
    } catch (const InputError& e) {
      throw InputError(std::string("wall ") + e.what());
    }
  }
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
    walls_.lo[a] = lo[a];
    walls_.hi[a] = hi[a];
  }
  walls_.enabled = o.walls & ((1u << (2 * D)) - 1u);
}

template <int D>
std::uint32_t Simulation<D>::add_particle(const V& position, const V& velocity, Real radius, Real mass, Real inertia,
                                          const S& spin) {
  if (prepared_) throw Error("add_particle: particles can only be added before the first step");
  const std::string who = "particle " + std::to_string(bodies_.radius.size());
  if (bodies_.radius.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(who + ": too many particles (indices are 32-bit)");
  if (!position.allFinite()) throw InputError(who + ": position " + point<D>(position) + " must be finite");
  if (!velocity.allFinite()) throw InputError(who + ": velocity " + point<D>(velocity) + " must be finite");
  if (!spin.allFinite()) throw InputError(who + ": angular velocity must be finite");
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError(who + ": radius " + number(radius) + " must be finite and > 0");
  if (!(mass > 0) || !std::isfinite(mass)) throw InputError(who + ": mass " + number(mass) + " must be finite and > 0");
  if (!(inertia > 0) || !std::isfinite(inertia))
    throw InputError(who + ": moment of inertia " + number(inertia) + " must be finite and > 0");
  const auto index = static_cast<std::uint32_t>(bodies_.radius.size());
  bodies_.radius.push_back(radius);
  bodies_.mass.push_back(mass);
  bodies_.inv_mass.push_back(1.0 / mass);
  bodies_.inv_inertia.push_back(1.0 / inertia);
  // The same expression as Bodies::load() uses, so a resumed run has the same bits.
  bodies_.lever.push_back(radius * radius * bodies_.inv_inertia.back());
  motion_.x.push_back(position);
  motion_.v.push_back(velocity);
  motion_.f.push_back(V::Zero());
  motion_.acc.push_back(V::Zero());
  const Real dt = options_.dt;
  motion_.d1.push_back(velocity * dt);
  motion_.d2.push_back(V::Zero());
  motion_.d3.push_back(V::Zero());
  motion_.d4.push_back(V::Zero());
  const S w = options_.model.friction() ? spin : S::Zero();
  motion_.w.push_back(w);
  motion_.torque.push_back(S::Zero());
  motion_.wacc.push_back(S::Zero());
  motion_.s1.push_back(w * dt);
  motion_.s2.push_back(S::Zero());
  motion_.s3.push_back(S::Zero());
  motion_.s4.push_back(S::Zero());
  return index;
}

template <int D>
Real Simulation<D>::box_volume() const {
  Real v = 1;
  for (int a = 0; a < D; ++a) v *= walls_.hi[a] - walls_.lo[a];
  return v;
}

template <int D>
Real Simulation<D>::particle_volume() const {
  Real v = 0;
  for (Real r : bodies_.radius) v += D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

template <int D>
typename Simulation<D>::V Simulation<D>::velocity(std::size_t p) const {
  return motion_.v[p];
}

template <int D>
typename Simulation<D>::S Simulation<D>::spin(std::size_t p) const {
  return motion_.w[p];
}

template <int D>
Real Simulation<D>::kinetic_energy() const {
  Real e = 0;
  for (std::size_t p = 0; p < bodies_.radius.size(); ++p) e += bodies_.mass[p] * motion_.v[p].squaredNorm();
  if (spins_count())
    for (std::size_t p = 0; p < bodies_.radius.size(); ++p) e += motion_.w[p].squaredNorm() / bodies_.inv_inertia[p];
  return 0.5 * e;
}

template <int D>
Real Simulation<D>::kinetic_energy(std::size_t p) const {
  Real e = bodies_.mass[p] * motion_.v[p].squaredNorm();
  if (spins_count()) e += motion_.w[p].squaredNorm() / bodies_.inv_inertia[p];
  return 0.5 * e;
}

template <int D>
typename Simulation<D>::V Simulation<D>::momentum() const {
  V m = V::Zero();
  for (std::size_t p = 0; p < bodies_.radius.size(); ++p) m += bodies_.mass[p] * motion_.v[p];
  return m;
}

template <int D>
Real Simulation<D>::potential_energy() const {
  return (this->*potential_)();
}

template <int D>
void Simulation<D>::prepare() {
  validate_initial_state();
  bodies_.radius_max = *std::max_element(bodies_.radius.begin(), bodies_.radius.end());
  const auto& m = options_.model;
  const auto& o = options_;
  build_neighbours();
  (this->*forces_)(0.0);
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(o.gravity.data()).template head<D>();
  const Real h2 = 0.5 * o.dt * o.dt;
  for (std::size_t p = 0; p < bodies_.radius.size(); ++p) {
    motion_.acc[p] = motion_.f[p] * bodies_.inv_mass[p] + g;
    motion_.d2[p] = motion_.acc[p] * h2;
    if (m.friction()) {
      motion_.wacc[p] = motion_.torque[p] * bodies_.inv_inertia[p];
      motion_.s2[p] = motion_.wacc[p] * h2;
    }
  }
  prepared_ = true;
}

template <int D>
void Simulation<D>::run(std::uint64_t steps) {
  if (!prepared_) prepare();
  // On several threads the loop uses the Simulation's own team of threads
  // (threaded_step.hpp), made at its first threaded step.
  (this->*runner_)(steps);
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
  for (const V& x : motion_.x)
    if (!x.allFinite()) blow_up("a position is not finite");
  const Real per = ke / static_cast<Real>(bodies_.radius.size());
  if (worst_overlap_ > options_.max_overlap_fraction) {
    // A packing at rest whose overlap still grows is squeezed, not unstable:
    // measured, a disk locked in a box corner by wall friction mu >= 1 trips
    // the limit at 3e-10 per particle, heated (unstable) packings at 0.03-0.1
    // (docs/sensitivity.md, mu-1 and gear). A smaller dt cannot help the first.
    // The soft linear law trips it in the bulk at high density: 2d-linear's
    // largest pair overlap is 0.14-0.24 of d_ave at rho 0.88 (500 disks).
    constexpr Real kAtRest = 1e-6;  // kinetic energy per particle, m d_ave^2 / tau_c^2
    char buf[768];
    if (per < kAtRest) {
      std::snprintf(buf, sizeof buf,
                    "a contact was squeezed to %.3g of its contact distance (limit %.3g) at step %llu (t = %.6g tau_c) "
                    "while the packing was at rest (kinetic energy per particle %.2g): an overload, not an unstable "
                    "step, so a smaller dt will not help; the packing is compressed past what the contact law holds "
                    "within the limit: a soft law at high density (2d-linear past rho ~ 0.88), or a particle wedged "
                    "in a corner of the box by wall friction mu >= 1 (stop at a lower density; in the second case "
                    "turn wall friction off)",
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
