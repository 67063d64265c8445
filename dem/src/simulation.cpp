// The DEM stepping loops. Each (law, friction, zero-force rule, integrator)
// combination is one instantiation of run_impl; the constructor picks it once.
#include "forcenet/dem/simulation.hpp"

#include "message_format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <limits>
#include <numeric>
#include <numbers>
#include <ostream>

#include "forcenet/error.hpp"

namespace forcenet::dem {

std::string integrator_name(IntegratorKind kind) { return kind == IntegratorKind::Gear ? "gear" : "verlet"; }

IntegratorKind parse_integrator(const std::string& name) {
  if (name == "gear") return IntegratorKind::Gear;
  if (name == "verlet") return IntegratorKind::Verlet;
  throw InputError("unknown integrator '" + name + "' (expected gear or verlet)");
}

namespace {

// x^nu (= x^beta) of the two laws; the elastic factor x^delta is x times it.
// The linear law never calls pow() or sqrt().
struct LinearLaw {
  static Real root(Real) noexcept { return 1.0; }
};
struct HertzLaw {
  static Real root(Real x) noexcept { return std::sqrt(x); }
};

// omega x n (2D: omega about z) and n x f, the two cross products a contact needs.
inline Vec<2> spin_cross(const Spin<2>& w, const Vec<2>& n) { return Vec<2>(-w[0] * n[1], w[0] * n[0]); }
inline Vec<3> spin_cross(const Spin<3>& w, const Vec<3>& n) { return w.cross(n); }
inline Spin<2> torque_of(const Vec<2>& n, const Vec<2>& f) { return Spin<2>(n[0] * f[1] - n[1] * f[0]); }
inline Spin<3> torque_of(const Vec<3>& n, const Vec<3>& f) { return n.cross(f); }

template <class T>
void write_pod(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
void read_pod(std::istream& in, T& value) {
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw InputError("checkpoint is truncated");
}
template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write_pod(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void read_vector(std::istream& in, std::vector<T>& v, std::uint64_t max_size) {
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > max_size) throw InputError("checkpoint is corrupt (an array is too long)");
  v.resize(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw InputError("checkpoint is truncated");
}

constexpr char kMagic[8] = {'F', 'N', 'D', 'E', 'M', 'S', 'T', '1'};

using detail::number;

const char* wall_name(int w) {
  static const char* const names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  return names[w];
}

template <int D>
std::string point(const Vec<D>& x) {
  std::string s = "(";
  for (int a = 0; a < D; ++a) s += (a ? ", " : "") + number(x[a]);
  return s + ")";
}

// Every pair of particles closer than r_i + r_j, without a neighbour list:
// a sweep along x over the particles sorted by x (ties by index). Calls
// f(i, j, distance^2) with i < j.
template <int D, class F>
void for_touching_pairs(const std::vector<Vec<D>>& x, const std::vector<Real>& r, F&& f) {
  const std::size_t n = r.size();
  if (n < 2) return;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return x[a][0] < x[b][0]; });
  const Real r_max = *std::max_element(r.begin(), r.end());
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    const Real reach = r[i] + r_max;
    for (std::size_t l = k + 1; l < n; ++l) {
      const std::uint32_t j = order[l];
      if (x[j][0] - x[i][0] >= reach) break;
      const Real dij = r[i] + r[j];
      const Real d2 = (x[i] - x[j]).squaredNorm();
      if (d2 < dij * dij) f(std::min(i, j), std::max(i, j), d2);
    }
  }
}

}  // namespace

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
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::select() {
  runner_ = &Simulation::run_impl<Law, Friction, Rule, Kind>;
  forces_ = &Simulation::compute_forces<Law, Friction, Rule, false>;
  recorder_ = &Simulation::compute_forces<Law, Friction, Rule, true>;
}

template <int D>
void Simulation<D>::select_dispatch() {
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
typename Simulation<D>::V Simulation<D>::momentum() const {
  V m = V::Zero();
  for (std::size_t p = 0; p < radius_.size(); ++p) m += mass_[p] * v_[p];
  return m;
}

// --- forces --------------------------------------------------------------

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, bool Record>
void Simulation<D>::compute_forces(Real xi_dt) {
  const std::size_t n_particles = radius_.size();
  for (std::size_t p = 0; p < n_particles; ++p) f_[p].setZero();
  if constexpr (Friction)
    for (std::size_t p = 0; p < n_particles; ++p) torque_[p].setZero();
  const auto& m = options_.model;
  const Real k_n = m.k_n, gamma_n = m.gamma_n, k_t = m.k_t, gamma_t = m.gamma_t, mu = m.mu;
  Real worst = worst_overlap_;

  // The paper's Eq. (1) along n (pointing to the particle the force acts on),
  // with the zero-force rule; vn > 0 means separating.
  // Damping coefficients are capped at kappa / (dt * inverse effective mass)
  // (SimulationOptions::damping_limit): beyond that the explicit step would
  // overshoot the decay of the relative velocity it damps.
  const Real kappa_dt = options_.damping_limit > 0 ? options_.damping_limit / options_.dt : 0.0;
  std::uint64_t limited = 0;
  auto damping_coefficient = [&](Real coefficient, Real inv_mass) {
    if (kappa_dt > 0 && coefficient * inv_mass > kappa_dt) {
      ++limited;
      return kappa_dt / inv_mass;
    }
    return coefficient;
  };
  auto normal_force = [&](Real overlap, Real root, Real vn, Real inv_mass) {
    const Real elastic = k_n * overlap * root;
    const Real damping = -damping_coefficient(gamma_n * root, inv_mass) * vn;
    if constexpr (Rule == ZeroForceRule::Literal) {
      return elastic >= std::abs(damping) ? elastic + damping : 0.0;
    } else {
      const Real f = elastic + damping;
      return f > 0 ? f : 0.0;
    }
  };
  // Cundall-Strack: integrate, project, test force, Coulomb cap with the
  // spring rescaled by the same factor.
  auto tangential_force = [&](V& xi, const V& n, const V& vt, Real root, Real fn, Real inv_mass) {
    xi += vt * xi_dt;
    xi -= n * n.dot(xi);
    V ft = -(k_t * root) * xi - damping_coefficient(gamma_t * root, inv_mass) * vt;
    const Real cap = mu * fn;
    const Real ft2 = ft.squaredNorm();
    if (ft2 > cap * cap) {
      const Real s = cap / std::sqrt(ft2);
      ft *= s;
      xi *= s;
    }
    return ft;
  };

  const std::size_t n_pairs = pair_i_.size();
  counters_.pair_checks += n_pairs;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    const V dx = x_[i] - x_[j];
    const Real r2 = dx.squaredNorm();
    const Real ri = radius_[i], rj = radius_[j];
    const Real dij = ri + rj;
    if (r2 >= dij * dij) {
      if constexpr (Friction) xi_[k].setZero();
      if constexpr (Record) pair_fn_[k] = pair_ft_[k] = 0;
      continue;
    }
    const Real r = std::sqrt(r2);
    const V n = dx / r;
    const Real overlap = dij - r;
    worst = std::max(worst, overlap / dij);
    const Real root = Law::root(overlap);
    const V vrel = v_[i] - v_[j];
    const Real inv_mass = inv_mass_[i] + inv_mass_[j];
    const Real fn = normal_force(overlap, root, vrel.dot(n), inv_mass);
    V force = fn * n;
    if constexpr (Friction) {
      const V vc = vrel - spin_cross(ri * w_[i] + rj * w_[j], n);
      const V vt = vc - vc.dot(n) * n;
      const V ft = tangential_force(xi_[k], n, vt, root, fn, inv_mass + lever_[i] + lever_[j]);
      force += ft;
      const S tq = -torque_of(n, ft);
      torque_[i] += ri * tq;
      torque_[j] += rj * tq;
      if constexpr (Record) pair_ft_[k] = ft.norm();
    } else if constexpr (Record) {
      pair_ft_[k] = 0;
    }
    if constexpr (Record) pair_fn_[k] = fn;
    f_[i] += force;
    f_[j] -= force;
  }

  // Walls: only particles on the near-wall list are looked at.
  const std::size_t n_near = near_wall_.size();
  const Real vw = wall_speed_;
  for (std::size_t q = 0; q < n_near; ++q) {
    const std::uint32_t i = near_wall_[q];
    const unsigned mask = near_mask_[q];
    const Real ri = radius_[i];
    for (int w = 0; w < 2 * D; ++w) {
      if (!((mask >> w) & 1u)) continue;
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? hi_[a] - x_[i][a] : x_[i][a] - lo_[a];
      const Real overlap = ri - dist;
      V& xi = wall_xi_[static_cast<std::size_t>(i) * 2 * D + w];
      if (overlap <= 0) {
        if constexpr (Friction) xi.setZero();
        if constexpr (Record) wall_fn_[static_cast<std::size_t>(i) * 2 * D + w] = wall_ft_[static_cast<std::size_t>(i) * 2 * D + w] = 0;
        continue;
      }
      worst = std::max(worst, overlap / (2 * ri));  // of the diameter, as for pairs (r_i + r_j)
      V n = V::Zero();
      n[a] = upper ? -1.0 : 1.0;  // from the wall into the box; the wall moves along n
      const Real root = Law::root(overlap);
      const V vrel = v_[i] - vw * n;
      const Real fn = normal_force(overlap, root, vrel.dot(n), inv_mass_[i]);
      V force = fn * n;
      if constexpr (Friction) {
        const V vc = vrel - spin_cross(ri * w_[i], n);
        const V vt = vc - vc.dot(n) * n;
        const V ft = tangential_force(xi, n, vt, root, fn, inv_mass_[i] + lever_[i]);
        force += ft;
        torque_[i] -= ri * torque_of(n, ft);
        if constexpr (Record) wall_ft_[static_cast<std::size_t>(i) * 2 * D + w] = ft.norm();
      } else if constexpr (Record) {
        wall_ft_[static_cast<std::size_t>(i) * 2 * D + w] = 0;
      }
      if constexpr (Record) wall_fn_[static_cast<std::size_t>(i) * 2 * D + w] = fn;
      f_[i] += force;
    }
  }
  worst_overlap_ = worst;
  counters_.damping_limited += limited;
}

// --- neighbours ------------------------------------------------------------

template <int D>
void Simulation<D>::build_neighbours() {
  const std::size_t n = radius_.size();
  const Real skin = options_.skin;
  ++counters_.neighbour_builds;
  for (const V& x : x_)
    if (!x.allFinite()) blow_up("a position is not finite");

  // Cells at least one cut-off wide; few enough cells for sparse test scenes.
  Real cell = 2 * radius_max_ + skin;
  std::array<int, 3> count{1, 1, 1};
  std::array<Real, 3> width{1, 1, 1};
  const std::size_t max_cells = std::max<std::size_t>(64, 4 * n);
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < D; ++a) {
      const Real extent = hi_[a] - lo_[a];
      count[a] = std::max(1, static_cast<int>(std::min<Real>(extent / cell, 1e6)));
      width[a] = extent / count[a];
      total *= static_cast<std::size_t>(count[a]);
    }
    if (total <= max_cells) break;
    cell *= 1.5;
  }
  std::size_t total_cells = 1;
  for (int a = 0; a < D; ++a) total_cells *= static_cast<std::size_t>(count[a]);
  cell_head_.assign(total_cells, -1);
  cell_next_.assign(n, -1);
  std::vector<std::array<int, 3>> cell_of(n);
  auto cell_index = [&](const std::array<int, 3>& c) {
    std::size_t idx = 0;
    for (int a = D - 1; a >= 0; --a) idx = idx * static_cast<std::size_t>(count[a]) + static_cast<std::size_t>(c[a]);
    return idx;
  };
  for (std::size_t p = n; p-- > 0;) {
    std::array<int, 3> c{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      // Clamping keeps particles pushed slightly past a wall in the edge cells;
      // it never separates two particles by more than one cell.
      const Real f = std::floor((x_[p][a] - lo_[a]) / width[a]);
      c[a] = static_cast<int>(std::clamp<Real>(f, 0, count[a] - 1));
    }
    cell_of[p] = c;
    const std::size_t idx = cell_index(c);
    cell_next_[p] = cell_head_[idx];
    cell_head_[idx] = static_cast<std::int32_t>(p);
  }

  std::vector<std::uint32_t> new_i, new_j;
  new_i.reserve(pair_i_.size() + n);
  new_j.reserve(pair_j_.size() + n);
  for (std::size_t p = 0; p < n; ++p) {
    scratch_.clear();
    const auto& c = cell_of[p];
    std::array<int, 3> lo_c{0, 0, 0}, hi_c{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      lo_c[a] = std::max(0, c[a] - 1);
      hi_c[a] = std::min(count[a] - 1, c[a] + 1);
    }
    const Real rp = radius_[p];
    std::array<int, 3> q{0, 0, 0};
    for (q[2] = (D == 3 ? lo_c[2] : 0); q[2] <= (D == 3 ? hi_c[2] : 0); ++q[2])
      for (q[1] = lo_c[1]; q[1] <= hi_c[1]; ++q[1])
        for (q[0] = lo_c[0]; q[0] <= hi_c[0]; ++q[0])
          for (std::int32_t j = cell_head_[cell_index(q)]; j >= 0; j = cell_next_[static_cast<std::size_t>(j)]) {
            if (static_cast<std::size_t>(j) <= p) continue;
            const Real cut = rp + radius_[static_cast<std::size_t>(j)] + skin;
            if ((x_[p] - x_[static_cast<std::size_t>(j)]).squaredNorm() < cut * cut)
              scratch_.push_back(static_cast<std::uint32_t>(j));
          }
    std::sort(scratch_.begin(), scratch_.end());
    for (std::uint32_t j : scratch_) {
      new_i.push_back(static_cast<std::uint32_t>(p));
      new_j.push_back(j);
    }
  }

  // Carry the springs of pairs present in both lists (both sorted by (i, j)).
  std::vector<V> new_xi(new_i.size(), V::Zero());
  if (options_.model.friction()) {
    std::size_t o = 0;
    for (std::size_t k = 0; k < new_i.size(); ++k) {
      const std::uint64_t key = (std::uint64_t{new_i[k]} << 32) | new_j[k];
      while (o < pair_i_.size() && ((std::uint64_t{pair_i_[o]} << 32) | pair_j_[o]) < key) ++o;
      if (o < pair_i_.size() && ((std::uint64_t{pair_i_[o]} << 32) | pair_j_[o]) == key) new_xi[k] = xi_[o];
    }
  }
  pair_i_ = std::move(new_i);
  pair_j_ = std::move(new_j);
  xi_ = std::move(new_xi);
  pair_fn_.assign(pair_i_.size(), 0);
  pair_ft_.assign(pair_i_.size(), 0);

  near_wall_.clear();
  near_mask_.clear();
  wall_xi_.resize(n * 2 * D, V::Zero());
  wall_fn_.assign(n * 2 * D, 0);
  wall_ft_.assign(n * 2 * D, 0);
  for (std::size_t p = 0; p < n; ++p) {
    unsigned mask = 0;
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? hi_[a] - x_[p][a] : x_[p][a] - lo_[a];
      if (dist < radius_[p] + skin) mask |= 1u << w;
    }
    if (mask) {
      near_wall_.push_back(static_cast<std::uint32_t>(p));
      near_mask_.push_back(static_cast<std::uint8_t>(mask));
    }
    for (int w = 0; w < 2 * D; ++w)
      if (!((mask >> w) & 1u)) wall_xi_[p * 2 * D + w].setZero();
  }
  x_build_ = x_;
  lo_build_ = lo_;
  hi_build_ = hi_;
}

template <int D>
bool Simulation<D>::needs_rebuild() const {
  Real worst2 = 0;
  const std::size_t n = x_.size();
  for (std::size_t p = 0; p < n; ++p) worst2 = std::max(worst2, (x_[p] - x_build_[p]).squaredNorm());
  const Real disp = std::sqrt(worst2);
  Real wall_move = 0;
  for (int a = 0; a < D; ++a)
    wall_move = std::max({wall_move, std::abs(lo_[a] - lo_build_[a]), std::abs(hi_[a] - hi_build_[a])});
  const Real skin = options_.skin;
  return 2 * disp > skin || disp + wall_move > skin;
}

template <int D>
void Simulation<D>::move_walls() {
  if (wall_speed_ == 0) return;
  const Real step = wall_speed_ * options_.dt;
  for (int a = 0; a < D; ++a) {
    if (wall_enabled(2 * a)) lo_[a] += step;
    if (wall_enabled(2 * a + 1)) hi_[a] -= step;
    if (!(hi_[a] > lo_[a])) throw InputError("the walls have met: compression went past a zero-size box");
  }
}

// --- stepping ----------------------------------------------------------------

// --- start-up checks (docs/dem.md, "Input validation") --------------------------

template <int D>
TimeStepBound Simulation<D>::time_step_bound() const {
  if (radius_.empty()) throw InputError("the simulation has no particles");
  const auto& m = options_.model;
  const auto& o = options_;
  const bool hertz = m.law == NormalLaw::Hertz;
  TimeStepBound b;
  // The stiffest contact at the largest overlap the run tolerates (the
  // blow-up limit), between the two lightest particles: a harmonic
  // oscillator of frequency omega, which velocity Verlet integrates stably
  // for omega dt < 2. We ask omega dt <= 1, a factor 2 for the several
  // contacts a particle has in a packing (their stiffnesses add).
  const Real m_min = *std::min_element(mass_.begin(), mass_.end());
  const Real r_min = *std::min_element(radius_.begin(), radius_.end());
  const Real reduced = radius_.size() > 1 ? 0.5 * m_min : m_min;
  const Real x_ref = o.max_overlap_fraction * 2 * r_min;
  const Real root = hertz ? std::sqrt(x_ref) : 1.0;
  const Real k_eff = (hertz ? 1.5 : 1.0) * m.k_n * root;  // dF/dx of k_n x^delta
  b.reference_overlap = x_ref;
  b.omega = std::sqrt(k_eff / reduced);
  b.elastic = 1.0 / b.omega;
  b.damping = std::numeric_limits<Real>::infinity();
  // Viscous damping: with damping_limit > 0 every contact's rate c / m_eff
  // is capped at damping_limit / dt, so it cannot destabilise the step. With
  // the cap off the rate at the reference overlap must satisfy rate dt <= 2,
  // the bound of velocity Verlet for x' = -rate x (the half-step velocity
  // is multiplied by 1 - rate dt per step); the tangential rate includes
  // rotation (1/m + R^2/I per body).
  if (o.damping_limit == 0) {
    Real rate = m.gamma_n * root / reduced;
    if (m.friction() && m.gamma_t > 0) {
      Real worst = 0;
      for (std::size_t p = 0; p < radius_.size(); ++p) worst = std::max(worst, inv_mass_[p] + lever_[p]);
      rate = std::max(rate, m.gamma_t * root * (radius_.size() > 1 ? 2 * worst : worst));
    }
    b.damping_rate = rate;
    if (rate > 0) b.damping = 2.0 / rate;
  }
  b.dt_max = std::min(b.elastic, b.damping);
  char buf[512];
  if (b.damping < b.elastic) {
    std::snprintf(buf, sizeof buf,
                  "damping_limit = 0 leaves the damping uncapped: rate gamma x^nu / m_eff = %.4g at overlap %.4g, "
                  "rate dt <= 2 needs dt <= %.4g",
                  b.damping_rate, x_ref, b.damping);
  } else if (hertz) {
    std::snprintf(buf, sizeof buf,
                  "Hertz stiffness 1.5 k_n x^0.5 = %.4g at the reference overlap x = %.4g (max_overlap_fraction %.3g of "
                  "the smallest diameter), reduced mass %.4g: omega dt <= 1 needs dt <= %.4g",
                  k_eff, x_ref, o.max_overlap_fraction, reduced, b.elastic);
  } else {
    std::snprintf(buf, sizeof buf,
                  "linear stiffness k_n = %.4g, reduced mass %.4g of the lightest pair: omega dt <= 1 needs dt <= %.4g",
                  k_eff, reduced, b.elastic);
  }
  b.reason = buf;
  return b;
}

template <int D>
void Simulation<D>::validate_initial_state() const {
  if (radius_.empty()) throw InputError("the simulation has no particles");
  const auto& o = options_;
  const TimeStepBound b = time_step_bound();
  if (b.omega * o.dt > 1.0 || b.damping_rate * o.dt > 2.0) {
    char buf[768];
    std::snprintf(buf, sizeof buf, "dt = %.4g tau_c is above the stability bound %.4g tau_c of this contact model (%s)",
                  o.dt, b.dt_max, b.reason.c_str());
    throw InputError(buf);
  }
  const Real tol = o.initial_overlap_tolerance;
  const std::size_t n = radius_.size();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? hi_[a] - x_[p][a] : x_[p][a] - lo_[a];
      const std::string who = "particle " + std::to_string(p) + " at " + point<D>(x_[p]);
      if (!(dist > 0))
        throw InputError(who + " is outside the box: its centre is beyond the wall " + wall_name(w) + " at " +
                         number(upper ? hi_[a] : lo_[a]));
      const Real overlap = radius_[p] - dist;
      if (overlap > tol * 2 * radius_[p])
        throw InputError(who + " crosses the wall " + wall_name(w) + ": overlap " + number(overlap) + " is " +
                         number(overlap / (2 * radius_[p])) + " of its diameter, above initial_overlap_tolerance " +
                         number(tol));
    }
  std::size_t bad = 0;
  std::uint32_t bi = 0, bj = 0;
  Real worst = -1;
  for_touching_pairs<D>(x_, radius_, [&](std::uint32_t i, std::uint32_t j, Real d2) {
    const Real dij = radius_[i] + radius_[j];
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
    const Real dij = radius_[bi] + radius_[bj];
    throw InputError("particles " + std::to_string(bi) + " and " + std::to_string(bj) + " overlap by " +
                     number(worst * dij) + " = " + number(worst) + " of their contact distance " + number(dij) +
                     ", above initial_overlap_tolerance " + number(tol) +
                     (bad > 1 ? " (the worst of " + std::to_string(bad) + " such pairs)" : std::string()));
  }
}

template <int D>
Real Simulation<D>::potential_energy() const {
  const auto& m = options_.model;
  const bool hertz = m.law == NormalLaw::Hertz;
  auto normal = [&](Real x) { return hertz ? 0.4 * m.k_n * x * x * std::sqrt(x) : 0.5 * m.k_n * x * x; };
  Real e = 0;
  for_touching_pairs<D>(x_, radius_, [&](std::uint32_t i, std::uint32_t j, Real d2) {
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
        e += 0.5 * m.k_t * (hertz ? std::sqrt(overlap) : 1.0) * xi.squaredNorm();
      }
    }
  if (m.friction())
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const Real dij = radius_[i] + radius_[j];
      const Real r2 = (x_[i] - x_[j]).squaredNorm();
      if (r2 >= dij * dij) continue;
      const Real overlap = dij - std::sqrt(r2);
      e += 0.5 * m.k_t * (hertz ? std::sqrt(overlap) : 1.0) * xi_[k].squaredNorm();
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
  (this->*runner_)(steps);
  check_health("end of run");
}

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::run_impl(std::uint64_t steps) {
  const std::size_t n = radius_.size();
  const Real dt = options_.dt, inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(options_.gravity.data()).template head<D>();
  const bool gravity = !g.isZero(0.0);
  const std::uint32_t interval = options_.check_interval;
  for (std::uint64_t s = 0; s < steps; ++s) {
    move_walls();
    if constexpr (Kind == IntegratorKind::Gear) {
      // Predictor: Taylor (Pascal triangle) on the scaled derivatives.
      for (std::size_t p = 0; p < n; ++p) {
        x_[p] += d1_[p] + d2_[p] + d3_[p] + d4_[p];
        d1_[p] += 2 * d2_[p] + 3 * d3_[p] + 4 * d4_[p];
        d2_[p] += 3 * d3_[p] + 6 * d4_[p];
        d3_[p] += 4 * d4_[p];
        v_[p] = d1_[p] * inv_dt;
      }
      if constexpr (Friction)
        for (std::size_t p = 0; p < n; ++p) {
          s1_[p] += 2 * s2_[p] + 3 * s3_[p] + 4 * s4_[p];
          s2_[p] += 3 * s3_[p] + 6 * s4_[p];
          s3_[p] += 4 * s4_[p];
          w_[p] = s1_[p] * inv_dt;
        }
    } else {
      for (std::size_t p = 0; p < n; ++p) {
        x_[p] += v_[p] * dt + acc_[p] * h2;
        v_[p] += acc_[p] * (0.5 * dt);
      }
      if constexpr (Friction)
        for (std::size_t p = 0; p < n; ++p) w_[p] += wacc_[p] * (0.5 * dt);
    }
    if (needs_rebuild()) build_neighbours();
    compute_forces<Law, Friction, Rule, false>(dt);
    if constexpr (Kind == IntegratorKind::Gear) {
      constexpr Real c0 = kGearCorrector[0], c1 = kGearCorrector[1], c3 = kGearCorrector[3], c4 = kGearCorrector[4];
      for (std::size_t p = 0; p < n; ++p) {
        V a = f_[p] * inv_mass_[p];
        if (gravity) a += g;
        const V corr = a * h2 - d2_[p];
        x_[p] += c0 * corr;
        d1_[p] += c1 * corr;
        d2_[p] += corr;
        d3_[p] += c3 * corr;
        d4_[p] += c4 * corr;
        v_[p] = d1_[p] * inv_dt;
      }
      if constexpr (Friction)
        for (std::size_t p = 0; p < n; ++p) {
          const S corr = torque_[p] * (inv_inertia_[p] * h2) - s2_[p];
          s1_[p] += c1 * corr;
          s2_[p] += corr;
          s3_[p] += c3 * corr;
          s4_[p] += c4 * corr;
          w_[p] = s1_[p] * inv_dt;
        }
    } else {
      for (std::size_t p = 0; p < n; ++p) {
        acc_[p] = f_[p] * inv_mass_[p];
        if (gravity) acc_[p] += g;
        v_[p] += acc_[p] * (0.5 * dt);
      }
      if constexpr (Friction)
        for (std::size_t p = 0; p < n; ++p) {
          wacc_[p] = torque_[p] * inv_inertia_[p];
          w_[p] += wacc_[p] * (0.5 * dt);
        }
    }
    ++step_;
    ++counters_.steps;
    if (step_ % interval == 0) check_health("step");
  }
}

template <int D>
void Simulation<D>::blow_up(const std::string& why) const {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "the simulation blew up at step %llu (t = %.6g tau_c): %s; dt = %.4g tau_c is probably too "
                "large for this state, try dt = %.4g%s",
                static_cast<unsigned long long>(step_), time(), why.c_str(), options_.dt, 0.5 * options_.dt,
                options_.integrator == IntegratorKind::Gear
                    ? " (Gear's predictor-corrector is stable only for omega dt < ~0.3 and damping rate * dt < ~0.28; "
                      "velocity Verlet tolerates several times more)"
                    : "");
  throw Error(buf);
}

template <int D>
void Simulation<D>::check_health(const char*) const {
  const Real ke = kinetic_energy();
  if (!std::isfinite(ke)) blow_up("the kinetic energy is not finite");
  for (const V& x : x_)
    if (!x.allFinite()) blow_up("a position is not finite");
  if (worst_overlap_ > options_.max_overlap_fraction) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "an overlap reached %.3g of the contact distance (limit %.3g)", worst_overlap_,
                  options_.max_overlap_fraction);
    blow_up(buf);
  }
  const Real per = ke / static_cast<Real>(radius_.size());
  if (per > options_.max_kinetic_energy_per_particle) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the kinetic energy per particle reached %.3g (limit %.3g)", per,
                  options_.max_kinetic_energy_per_particle);
    blow_up(buf);
  }
  const_cast<Simulation*>(this)->worst_overlap_ = 0;
}

// --- output --------------------------------------------------------------------

template <int D>
topology::ContactNetwork Simulation<D>::snapshot() const {
  Simulation copy = *this;
  if (!copy.prepared_) copy.prepare();
  else copy.build_neighbours();
  (copy.*copy.recorder_)(0.0);
  topology::ContactNetwork net(D);
  const std::size_t n = radius_.size();
  for (std::size_t p = 0; p < n; ++p) {
    const auto idx = net.add_particle(static_cast<ParticleId>(p));
    std::array<Coord, 3> pos{0, 0, 0};
    for (int a = 0; a < D; ++a) pos[a] = x_[p][a];
    net.set_geometry(idx, pos, radius_[p]);
  }
  for (std::size_t k = 0; k < copy.pair_i_.size(); ++k) {
    const std::uint32_t i = copy.pair_i_[k], j = copy.pair_j_[k];
    const Real dij = radius_[i] + radius_[j];
    if ((x_[i] - x_[j]).squaredNorm() >= dij * dij) continue;
    const Real fn = copy.pair_fn_[k], ft = copy.pair_ft_[k];
    net.add_contact(i, j, std::sqrt(fn * fn + ft * ft), fn, ft);
  }
  for (std::size_t q = 0; q < copy.near_wall_.size(); ++q) {
    const std::uint32_t i = copy.near_wall_[q];
    for (int w = 0; w < 2 * D; ++w) {
      if (!((copy.near_mask_[q] >> w) & 1u)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? hi_[a] - x_[i][a] : x_[i][a] - lo_[a];
      if (dist >= radius_[i]) continue;
      const std::size_t slot = static_cast<std::size_t>(i) * 2 * D + w;
      const Real fn = copy.wall_fn_[slot], ft = copy.wall_ft_[slot];
      net.add_wall_contact(i, static_cast<topology::Wall>(w), std::sqrt(fn * fn + ft * ft), fn, ft);
    }
  }
  return net;
}

template <int D>
std::array<Real, 6> Simulation<D>::wall_forces() const {
  const auto net = snapshot();
  std::array<Real, 6> total{};
  for (std::size_t c = 0; c < net.wall_contact_count(); ++c)
    total[static_cast<std::size_t>(net.wall_contact_wall(c))] += net.wall_contact_normal(c);
  return total;
}

// --- checkpoints -----------------------------------------------------------------

template <int D>
void Simulation<D>::save_state(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  write_pod(out, static_cast<std::int32_t>(D));
  write_pod(out, static_cast<std::uint64_t>(radius_.size()));
  write_pod(out, static_cast<std::int32_t>(options_.integrator));
  write_pod(out, options_.dt);
  write_pod(out, options_.model.k_n);
  write_pod(out, options_.model.gamma_n);
  write_pod(out, options_.model.mu);
  write_pod(out, step_);
  write_pod(out, static_cast<std::uint8_t>(prepared_));
  write_pod(out, wall_speed_);
  write_pod(out, lo_);
  write_pod(out, hi_);
  write_vector(out, radius_);
  write_vector(out, mass_);
  write_vector(out, inv_inertia_);
  for (const auto* v : {&x_, &v_, &acc_, &d1_, &d2_, &d3_, &d4_}) write_vector(out, *v);
  for (const auto* v : {&w_, &wacc_, &s1_, &s2_, &s3_, &s4_}) write_vector(out, *v);
  // Springs: only pairs in touch carry one (the others are zero).
  std::vector<std::uint32_t> ti, tj;
  std::vector<V> txi;
  for (std::size_t k = 0; k < pair_i_.size(); ++k)
    if (!xi_[k].isZero(0.0)) {
      ti.push_back(pair_i_[k]);
      tj.push_back(pair_j_[k]);
      txi.push_back(xi_[k]);
    }
  write_vector(out, ti);
  write_vector(out, tj);
  write_vector(out, txi);
  write_vector(out, wall_xi_);
  if (!out) throw Error("could not write the simulation state");
}

template <int D>
void Simulation<D>::load_state(std::istream& in) {
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) throw InputError("not a forcenet DEM checkpoint");
  std::int32_t dim = 0, integrator = 0;
  std::uint64_t count = 0;
  read_pod(in, dim);
  read_pod(in, count);
  read_pod(in, integrator);
  Real dt = 0, k_n = 0, gamma_n = 0, mu = 0;
  read_pod(in, dt);
  read_pod(in, k_n);
  read_pod(in, gamma_n);
  read_pod(in, mu);
  if (dim != D || count != radius_.size() || integrator != static_cast<std::int32_t>(options_.integrator) ||
      dt != options_.dt || k_n != options_.model.k_n || gamma_n != options_.model.gamma_n || mu != options_.model.mu)
    throw InputError("checkpoint was written by a simulation with different parameters");
  std::uint8_t prepared = 0;
  read_pod(in, step_);
  read_pod(in, prepared);
  read_pod(in, wall_speed_);
  read_pod(in, lo_);
  read_pod(in, hi_);
  const std::uint64_t n = count;
  read_vector(in, radius_, n);
  read_vector(in, mass_, n);
  read_vector(in, inv_inertia_, n);
  for (auto* v : {&x_, &v_, &acc_, &d1_, &d2_, &d3_, &d4_}) read_vector(in, *v, n);
  for (auto* v : {&w_, &wacc_, &s1_, &s2_, &s3_, &s4_}) read_vector(in, *v, n);
  std::vector<std::uint32_t> ti, tj;
  std::vector<V> txi;
  const std::uint64_t max_pairs = n * n;
  read_vector(in, ti, max_pairs);
  read_vector(in, tj, max_pairs);
  read_vector(in, txi, max_pairs);
  if (ti.size() != tj.size() || ti.size() != txi.size()) throw InputError("checkpoint is corrupt (spring arrays)");
  read_vector(in, wall_xi_, n * 2 * D);
  for (std::size_t k = 0; k < ti.size(); ++k)
    if (ti[k] >= n || tj[k] >= n) throw InputError("checkpoint is corrupt (spring particle index)");
  inv_mass_.resize(n);
  lever_.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    inv_mass_[p] = 1.0 / mass_[p];
    lever_[p] = radius_[p] * radius_[p] * inv_inertia_[p];
  }
  f_.assign(n, V::Zero());
  torque_.assign(n, S::Zero());
  radius_max_ = *std::max_element(radius_.begin(), radius_.end());
  pair_i_ = std::move(ti);
  pair_j_ = std::move(tj);
  xi_ = std::move(txi);
  prepared_ = prepared != 0;
  // The list is rebuilt from the restored positions; springs carry over.
  // Results do not depend on when the list was built: non-touching pairs
  // add nothing and touching ones are summed in (i, j) order either way.
  build_neighbours();
  worst_overlap_ = 0;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace forcenet::dem
