// The contact kernels of the pair loop (internal to dem/src; used by
// force_loop.hpp). pair_contact evaluates one contact; its 2- or 3-vectors
// fill at most one SSE register. contact_blocks runs the same law over
// blocks of kLanes touching pairs: each lane loads its own pair's inputs
// (gathered into vector registers), the law runs as one loop over the lanes
// that the compiler turns into packed AVX2 instructions (four lanes per
// instruction), and the forces are handed back one contact at a time in list
// order, so each particle's force is still summed in the order of the list.
// The AVX2 copy is chosen at run time (kernel_isa()); without AVX2 the pass is
// the scalar kernel (in SSE2 the blocks were slower than it), and so it is
// under a reading of the friction law other than the default (ContactLaw::
// default_readings(): the lanes implement only the default spring rule and
// slip velocity).
//
// Every lane does exactly the arithmetic of pair_contact, operation for
// operation and in the same order (Eigen's dot products and norms sum their
// terms from the first to the last; a product by 1 and a select do not change
// a value), so a contact gets the bits the scalar kernel gives it:
// the branches of the scalar kernel are selects here (the damping caps, the
// zero-force rule, the Coulomb cap) and the `limited` counter a sum of masks.
// That needs three things of the build (dem/CMakeLists.txt), none of which
// changes a value: no contraction of a product and a sum into one fused
// multiply-add (-ffp-contract=off, so that a build for a CPU with FMA gives
// the same bits as one for any x86-64), -fno-math-errno, without which GCC
// cannot vectorise std::sqrt, and -fno-trapping-math, without which it keeps
// the Coulomb cap's division in a branch. tests/dem/test_pair_kernel.cpp
// checks the bits against pair_contact (docs/dem.md, "The pair kernel").
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "contact_law.hpp"

namespace forcenet::dem::detail {

// The per-particle arrays a contact reads and writes, as plain pointers held
// in registers: through the vectors' members the compiler reloaded every
// data pointer through `this` on each pair, as a store of a force could, for
// all it knew, have changed them.
template <int D>
struct ParticleArrays {
  const Real* radius;
  const Real* inv_mass;
  const Real* lever;
  const Vec<D>* v;
  const Spin<D>* w;
  Vec<D>* f;
  Spin<D>* torque;
};

// One touching pair (r2 < (r_i + r_j)^2): Eq. (1) along the normal and,
// with friction, Cundall-Strack on the spring xi. Returns the force on i
// (j gets minus it) and sets tq, the torque factor (torque on i is r_i tq,
// on j r_j tq) and ft, the tangential force (for the snapshots).
// cap: the pair's damping caps (normal, tangential; damping_cap()).
template <class Law, bool Friction, int D, class Contact>
[[gnu::always_inline]] inline Vec<D> pair_contact(Contact& law, const ParticleArrays<D>& a, std::uint32_t i,
                                                  std::uint32_t j, const Vec<D>& dx, Real r2, Vec<D>& xi,
                                                  const std::array<Real, 2>& cap, Real& worst, Real& fn_out,
                                                  Spin<D>& tq, Vec<D>& ft_out) {
  using V = Vec<D>;
  const Real ri = a.radius[i], rj = a.radius[j];
  const Real dij = ri + rj;
  const Real r = std::sqrt(r2);
  // In 3D one division and three products instead of three divisions (Eigen
  // does not vectorise a 3-vector; in 2D the division is one packed
  // instruction either way, so 2D keeps it and its bits). This changed the 3D
  // trajectories' last bits (docs/performance.md, "Issue 16, item 2, second
  // round").
  V n;
  if constexpr (D == 3) n = dx * (1.0 / r);
  else n = dx / r;
  const Real overlap = dij - r;
  worst = std::max(worst, overlap / dij);
  const Real root = Law::root(overlap);
  const V vrel = a.v[i] - a.v[j];
  const Real inv_mass = a.inv_mass[i] + a.inv_mass[j];
  const Real fn = law.normal(overlap, root, vrel.dot(n), inv_mass, cap[0]);
  fn_out = fn;
  V force = fn * n;
  if constexpr (Friction) {
    const V vc = vrel - law.slip_spin(ri * a.w[i] + rj * a.w[j], n);
    const V vt = vc - vc.dot(n) * n;
    const V ft = law.tangential(xi, n, vt, root, fn, inv_mass + a.lever[i] + a.lever[j], cap[1]);
    force += ft;
    tq = -torque_of(n, ft);
    ft_out = ft;
  } else {
    ft_out = V::Zero();
  }
  return force;
}

// The same, adding the force and torque to both particles at once (the
// one-thread loop).
template <class Law, bool Friction, int D, class Contact>
[[gnu::always_inline]] inline Vec<D> pair_contact_add(Contact& law, const ParticleArrays<D>& a, std::uint32_t i,
                                                      std::uint32_t j, const Vec<D>& dx, Real r2, Vec<D>& xi,
                                                      const std::array<Real, 2>& cap, Real& worst, Real& fn_out) {
  Spin<D> tq;
  Vec<D> ft;
  const Vec<D> force = pair_contact<Law, Friction>(law, a, i, j, dx, r2, xi, cap, worst, fn_out, tq, ft);
  if constexpr (Friction) {
    a.torque[i] += a.radius[i] * tq;
    a.torque[j] += a.radius[j] * tq;
  }
  a.f[i] += force;
  a.f[j] -= force;
  return ft;
}

// Contacts per block: 8 doubles are two AVX2 registers per lane value, and
// the tail of the list (fewer than kLanes contacts, done by the scalar
// kernel) stays short.
inline constexpr int kLanes = 8;

// What a block reads per particle and per list pair (plain pointers, see
// ParticleArrays).
template <int D>
struct PairInputs {
  ParticleArrays<D> a;
  const Vec<D>* x;
  const std::uint32_t* pi;
  const std::uint32_t* pj;
  const std::array<Real, 2>* caps;
  Vec<D>* springs;  // read and written (friction only)
};

// The results of one block, lane by lane (force on i, torque factor,
// updated spring).
template <int D>
struct alignas(64) PairBlock {
  static constexpr int W = kLanes;
  static constexpr int T = D == 2 ? 1 : 3;  // spin components
  Real xi[D][W];
  Real force[D][W], tq[T][W];
};

// The contact law on the kLanes touching pairs tk[0, kLanes): pair_contact,
// lane by lane, without a branch. Each lane loads its own inputs (the
// vectoriser gathers them into registers: storing them into lane arrays first
// cost more than the packed arithmetic saved, as each packed load then waited
// for the scalar stores). worst: the largest overlap fraction; returns the
// number of capped damping coefficients.
template <class Law, bool Friction, ZeroForceRule Rule, int D>
[[gnu::always_inline]] inline std::uint64_t block_contacts(const ContactLaw<D, Law, Rule>& law,
                                                           const PairInputs<D>& in,
                                                           const std::uint32_t* __restrict tk, PairBlock<D>& b,
                                                           Real& worst) {
  constexpr int T = PairBlock<D>::T;
  // The vectors as arrays of doubles (a fixed-size Eigen vector is its D
  // coefficients, with no padding: sizeof checked below).
  static_assert(sizeof(Vec<D>) == D * sizeof(Real) && sizeof(Spin<D>) == T * sizeof(Real));
  const Real* __restrict const x = reinterpret_cast<const Real*>(in.x);
  const Real* __restrict const v = reinterpret_cast<const Real*>(in.a.v);
  const Real* __restrict const w = reinterpret_cast<const Real*>(in.a.w);
  const Real* __restrict const radius = in.a.radius;
  const Real* __restrict const inv_mass = in.a.inv_mass;
  const Real* __restrict const lever = in.a.lever;
  const Real* __restrict const caps = reinterpret_cast<const Real*>(in.caps);
  const Real* __restrict const springs = reinterpret_cast<const Real*>(in.springs);
  const std::uint32_t* __restrict const pi = in.pi;
  const std::uint32_t* __restrict const pj = in.pj;
  constexpr int W = kLanes;
  // No cap: a limit that no product exceeds (inf > inf is false), so the
  // select needs no second test.
  const Real kappa = law.kappa_dt > 0 ? law.kappa_dt : std::numeric_limits<Real>::infinity();
  const Real k_n = law.k_n, gamma_n = law.gamma_n, k_t = law.k_t, gamma_t = law.gamma_t, mu = law.mu;
  const Real xi_dt = law.xi_dt;
  alignas(64) Real lane_worst[W];
  alignas(64) Real lane_limited[W];  // 0, 1 or 2: exact in a double
  // The results, in arrays of this function (which nothing the lanes load
  // can alias), copied to b at the end.
  alignas(64) Real out_xi[D][W], out_force[D][W], out_tq[T][W];
  // The pairs' indices first (a gather of indices that then index a gather
  // is not vectorised).
  std::size_t lane_i[W], lane_j[W], lane_k[W];
  for (int l = 0; l < W; ++l) {
    lane_k[l] = tk[l];
    lane_i[l] = pi[tk[l]];
    lane_j[l] = pj[tk[l]];
  }
  for (int l = 0; l < W; ++l) {
    const std::size_t k = lane_k[l], i = lane_i[l], j = lane_j[l];
    // The differences and sums the scalar kernel forms first, formed the same way.
    Real dx[D], vr[D];
    for (int d = 0; d < D; ++d) {
      dx[d] = x[D * i + d] - x[D * j + d];
      vr[d] = v[D * i + d] - v[D * j + d];
    }
    const Real ri = radius[i], rj = radius[j];
    const Real dij = ri + rj;
    const Real im = inv_mass[i] + inv_mass[j];
    Real r2 = dx[0] * dx[0];
    for (int d = 1; d < D; ++d) r2 = r2 + dx[d] * dx[d];
    const Real r = std::sqrt(r2);
    Real n[D];
    if constexpr (D == 3) {
      const Real inv_r = 1.0 / r;
      for (int d = 0; d < D; ++d) n[d] = dx[d] * inv_r;
    } else {
      for (int d = 0; d < D; ++d) n[d] = dx[d] / r;
    }
    const Real overlap = dij - r;
    lane_worst[l] = overlap / dij;
    const Real root = Law::root(overlap);
    Real vn = vr[0] * n[0];
    for (int d = 1; d < D; ++d) vn = vn + vr[d] * n[d];
    // ContactLaw::normal
    const Real elastic = Law::elastic(k_n, overlap, root);
    const Real c_raw = gamma_n * root;
    const Real cap_n_value = caps[2 * k];
    const bool cap_n = c_raw * im > kappa;
    const Real c_n = cap_n ? cap_n_value : c_raw;
    const Real damping = -c_n * vn;
    Real fn;
    const Real sum = elastic + damping;
    if constexpr (Rule == ZeroForceRule::Literal) {
      fn = elastic >= std::abs(damping) ? sum : 0.0;
    } else {
      fn = sum > 0 ? sum : 0.0;
    }
    Real limited = cap_n ? 1.0 : 0.0;
    Real force[D];
    for (int d = 0; d < D; ++d) force[d] = fn * n[d];
    if constexpr (Friction) {
      // vc = vrel - ws x n, vt = vc - (vc . n) n
      Real ws[T];
      for (int t = 0; t < T; ++t) ws[t] = ri * w[T * i + t] + rj * w[T * j + t];
      Real vc[D];
      if constexpr (D == 2) {
        vc[0] = vr[0] - (-ws[0]) * n[1];
        vc[1] = vr[1] - ws[0] * n[0];
      } else {
        vc[0] = vr[0] - (ws[1] * n[2] - ws[2] * n[1]);
        vc[1] = vr[1] - (ws[2] * n[0] - ws[0] * n[2]);
        vc[2] = vr[2] - (ws[0] * n[1] - ws[1] * n[0]);
      }
      Real vcn = vc[0] * n[0];
      for (int d = 1; d < D; ++d) vcn = vcn + vc[d] * n[d];
      Real vt[D], xi[D];
      for (int d = 0; d < D; ++d) {
        vt[d] = vc[d] - vcn * n[d];
        xi[d] = springs[D * k + d] + vt[d] * xi_dt;
      }
      // ContactLaw::tangential
      Real nxi = n[0] * xi[0];
      for (int d = 1; d < D; ++d) nxi = nxi + n[d] * xi[d];
      for (int d = 0; d < D; ++d) xi[d] = xi[d] - n[d] * nxi;
      const Real ct_raw = gamma_t * root;
      const Real cap_t_value = caps[2 * k + 1];
      const Real imt = im + lever[i] + lever[j];
      const bool cap_t = ct_raw * imt > kappa;
      const Real c_t = cap_t ? cap_t_value : ct_raw;
      limited += cap_t ? 1.0 : 0.0;
      const Real spring = -(k_t * root);
      Real ft[D];
      for (int d = 0; d < D; ++d) ft[d] = spring * xi[d] - c_t * vt[d];
      const Real coulomb = mu * fn;
      Real ft2 = ft[0] * ft[0];
      for (int d = 1; d < D; ++d) ft2 = ft2 + ft[d] * ft[d];
      // A product by 1 leaves a value as it is: the uncapped lanes take s = 1.
      const Real s = ft2 > coulomb * coulomb ? coulomb / std::sqrt(ft2) : 1.0;
      for (int d = 0; d < D; ++d) {
        ft[d] = ft[d] * s;
        out_xi[d][l] = xi[d] * s;
        force[d] = force[d] + ft[d];
      }
      if constexpr (D == 2) {
        out_tq[0][l] = -(n[0] * ft[1] - n[1] * ft[0]);
      } else {
        out_tq[0][l] = -(n[1] * ft[2] - n[2] * ft[1]);
        out_tq[1][l] = -(n[2] * ft[0] - n[0] * ft[2]);
        out_tq[2][l] = -(n[0] * ft[1] - n[1] * ft[0]);
      }
    }
    for (int d = 0; d < D; ++d) out_force[d][l] = force[d];
    lane_limited[l] = limited;
  }
  for (int l = 0; l < W; ++l) {
    for (int d = 0; d < D; ++d) {
      b.force[d][l] = out_force[d][l];
      if constexpr (Friction) b.xi[d][l] = out_xi[d][l];
    }
    if constexpr (Friction)
      for (int t = 0; t < T; ++t) b.tq[t][l] = out_tq[t][l];
  }
  std::uint64_t limited = 0;
  for (int l = 0; l < W; ++l) {
    worst = std::max(worst, lane_worst[l]);  // in lane order, as the scalar kernel
    limited += static_cast<std::uint64_t>(lane_limited[l]);
  }
  return limited;
}

// List pair k by the scalar kernel, handed to emit: the contacts left after
// the last whole block, and every contact without AVX2.
template <class Law, bool Friction, int D, class Contact, class Emit>
[[gnu::always_inline]] inline void scalar_contact(Contact& law, const PairInputs<D>& in, std::uint32_t k, Real& worst,
                                                  Emit& emit) {
  const std::uint32_t i = in.pi[k], j = in.pj[k];
  const Vec<D> dx = in.x[i] - in.x[j];
  Vec<D> unused;
  Vec<D>& xi = Friction ? in.springs[k] : unused;
  Real fn;
  Spin<D> tq;
  Vec<D> ft;
  const Vec<D> force =
      pair_contact<Law, Friction>(law, in.a, i, j, dx, dx.squaredNorm(), xi, in.caps[k], worst, fn, tq, ft);
  if constexpr (!Friction) tq.setZero();
  emit(k, i, j, force, tq);
}

// The touching pairs tk[q0, q1) of the list: full blocks through the lane
// kernel, the rest (fewer than kLanes) through pair_contact; then, for each
// contact in list order, emit(k, i, j, force on i, torque factor). The
// springs of the contacts are updated in place.
template <class Law, bool Friction, ZeroForceRule Rule, int D, class Emit>
[[gnu::always_inline]] inline void contact_blocks_body(ContactLaw<D, Law, Rule>& law, const PairInputs<D>& in,
                                                       const std::uint32_t* tk, std::size_t q0, std::size_t q1,
                                                       Real& worst, Emit& emit) {
  constexpr int W = kLanes;
  PairBlock<D> b;
  std::size_t q = q0;
  for (; q + W <= q1; q += W) {
    law.limited += block_contacts<Law, Friction>(law, in, tk + q, b, worst);
    for (int l = 0; l < W; ++l) {
      const std::uint32_t k = tk[q + l];
      Vec<D> force;
      Spin<D> tq;
      for (int d = 0; d < D; ++d) force[d] = b.force[d][l];
      if constexpr (Friction) {
        for (int t = 0; t < PairBlock<D>::T; ++t) tq[t] = b.tq[t][l];
        Vec<D>& xi = in.springs[k];
        for (int d = 0; d < D; ++d) xi[d] = b.xi[d][l];
      } else {
        tq.setZero();
      }
      emit(k, in.pi[k], in.pj[k], force, tq);
    }
  }
  for (; q < q1; ++q) scalar_contact<Law, Friction>(law, in, tk[q], worst, emit);
}

// The instruction sets the block kernel is compiled for. Both give the same
// bits (the same operations, each rounded once: the library is built with
// -ffp-contract=off, and AVX2 without FMA has no fused operation to contract
// to); AVX2 runs four lanes per instruction instead of two and gathers with
// fewer instructions. tests/dem/test_pair_kernel.cpp checks both against the
// scalar kernel.
enum class KernelIsa { Baseline, Avx2 };

// Chosen once per process: AVX2 when the CPU has it, unless the environment
// variable FORCENET_DEM_KERNEL is "baseline" (for measurements and tests; any
// other value is ignored).
KernelIsa kernel_isa();

// Without AVX2: the scalar kernel, contact after contact (the blocks in SSE2,
// two lanes per instruction, were slower than it: 20.4 against 25.0 M
// particle-steps/s on the dense 2D state, as the gathers cost more than the
// packed arithmetic saves, and Eigen already packs the 2D vectors).
template <class Law, bool Friction, ZeroForceRule Rule, int D, class Emit>
[[gnu::noinline]] void contact_blocks_baseline(ContactLaw<D, Law, Rule>& law, const PairInputs<D>& in,
                                               const std::uint32_t* tk, std::size_t q0, std::size_t q1, Real& worst,
                                               Emit& emit) {
  for (std::size_t q = q0; q < q1; ++q) scalar_contact<Law, Friction>(law, in, tk[q], worst, emit);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FORCENET_DEM_HAVE_AVX2_KERNEL 1
template <class Law, bool Friction, ZeroForceRule Rule, int D, class Emit>
[[gnu::noinline, gnu::target("avx2")]] void contact_blocks_avx2(ContactLaw<D, Law, Rule>& law,
                                                                const PairInputs<D>& in, const std::uint32_t* tk,
                                                                std::size_t q0, std::size_t q1, Real& worst,
                                                                Emit& emit) {
  // The lanes run the default readings only (ContactLaw::default_readings);
  // the others take the scalar kernel (docs/dem.md, "Readings of the contact
  // law"). Tested here, inside the kernel: tested by the caller, the flag was
  // kept in a register across its first pass and cost that loop a move per
  // list pair (+0.4 % of the 3D step's instructions).
  if (Friction && !law.default_readings()) {
    for (std::size_t q = q0; q < q1; ++q) scalar_contact<Law, Friction>(law, in, tk[q], worst, emit);
    return;
  }
  contact_blocks_body<Law, Friction>(law, in, tk, q0, q1, worst, emit);
}
#endif

// The block kernel of the CPU (kernel_isa()), or of `isa` when given.
template <class Law, bool Friction, ZeroForceRule Rule, int D, class Emit>
inline void contact_blocks(ContactLaw<D, Law, Rule>& law, const PairInputs<D>& in, const std::uint32_t* tk,
                           std::size_t q0, std::size_t q1, Real& worst, Emit&& emit,
                           KernelIsa isa = kernel_isa()) {
#ifdef FORCENET_DEM_HAVE_AVX2_KERNEL
  if (isa == KernelIsa::Avx2) {
    contact_blocks_avx2<Law, Friction>(law, in, tk, q0, q1, worst, emit);
    return;
  }
#endif
  (void)isa;
  contact_blocks_baseline<Law, Friction>(law, in, tk, q0, q1, worst, emit);
}

}  // namespace forcenet::dem::detail
