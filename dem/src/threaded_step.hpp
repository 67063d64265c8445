// The threaded stepping loop (internal to dem/src; included by
// dispatch_select.hpp): one system on options_.threads threads, with the
// bits of the one-thread loop (integrators.hpp, force_loop.hpp) and one
// synchronisation of the threads per step.
//
// Each thread owns a contiguous range of particles (index order is close to
// spatial order: particles start on a grid and barely move in a dense
// packing), cut at each neighbour build so that the ranges carry about the
// same number of list pairs. A list pair whose two particles have different
// owners (a cross pair) is computed by both owners, from the same inputs with
// the same arithmetic, so both get the same force and the same spring: each
// thread keeps its own copy of those springs, and no thread ever waits for
// another's pair results. The copy of the owner of the pair's i (whose list
// range holds the pair) is written back to the list at the end of every
// job, so checkpoints, snapshots and the next neighbour build see the
// springs where one thread keeps them.
//
// A thread's step, for its own particles only:
//   1. its cross pairs' contact law, into a small buffer;
//   2. each particle's force and torque summed in list order, as the
//      one-thread loop sums them: first the cross pairs whose i belongs to an
//      earlier range (their list indices precede every pair of this range),
//      then the pairs internal to the range, through the one-thread kernel
//      and scatter, then the cross pairs whose j belongs to a later range
//      (in a particle's block of the sorted list, its j's beyond the range
//      come after all the others); then its walls;
//   3. the corrector and, unless the job ends there, the next step's
//      predictor, in one pass per particle, as the one-thread loops;
//   4. its particles that other ranges' cross pairs read (the boundary set)
//      copied into the buffer of the next step's parity, and the largest
//      displacement since the last build; then a release of its step counter,
//      and the one wait: until every other thread has released the same
//      count. A cross pair reads both particles from that buffer only, never
//      from another thread's arrays, which their owner is rewriting while the
//      others compute: the buffer of a parity is written again only two
//      steps later, after its readers have released the step in between.
// All threads then know the largest displacement of the step and the walls
// (each moves its own copy of them, by the same additions as move_walls), so
// they take the same decision: go on, or end the job where the list must be
// rebuilt. A job runs at most to the next health check or the end of the
// run() call; the caller's thread (thread 0) then does what is serial: the
// health check, a list build and the new partition, and the predictor of a
// step that follows a health check.
//
// Pairs apart contribute nothing to a sum, as in the one-thread loop; a cross
// pair apart adds +0, which leaves a sum that started at +0 unchanged. So the
// forces, springs and trajectories have the bits of one thread whatever the
// number of threads and the cut of the ranges. The damping-cap counter
// counts each cross pair once (at its i's owner).
//
// The threads are a team of std::threads kept by the Simulation between
// run() calls (a team of dedicated threads, not TBB tasks: a thread that
// waits for another one's step needs that one to be running, which a task
// scheduler does not promise). They spin at the synchronisation, yield the
// core when the wait grows long (a loaded machine), and sleep after about a
// millisecond without a job.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "pair_kernel.hpp"
#include "wall_contacts.hpp"

namespace forcenet::dem {

namespace detail {

inline void spin_pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// Until ready(): spinning for a few microseconds, then yielding the core
// (the thread waited for is not running: more threads than cores, or a
// loaded machine).
template <class Ready>
inline void wait_until(const Ready& ready) {
  for (int s = 0; s < 4096; ++s) {
    if (ready()) return;
    spin_pause();
  }
  while (!ready()) std::this_thread::yield();
}

// The threads of one Simulation: the caller (thread 0) and size() - 1
// helpers. run(job) calls job(t) once on each thread t and returns when all
// have returned. Each thread also has a cache line of its own (line(t)) for
// the job's synchronisation: a step counter it releases, and its value of
// the step (double-buffered by the counter's parity).
class StepTeam {
 public:
  struct alignas(64) Line {
    std::atomic<std::uint64_t> step{0};
    Real moved2[2] = {0, 0};
    std::atomic<std::uint64_t> done{0};  // jobs finished by this helper
  };

  explicit StepTeam(unsigned threads) : size_(threads), lines_(threads) {
    helpers_.reserve(size_ - 1);
    try {
      for (unsigned t = 1; t < size_; ++t) helpers_.emplace_back([this, t] { helper(t); });
    } catch (...) {
      stop();
      throw;
    }
  }
  StepTeam(const StepTeam&) = delete;
  StepTeam& operator=(const StepTeam&) = delete;
  ~StepTeam() { stop(); }

  unsigned size() const noexcept { return size_; }
  Line& line(unsigned t) noexcept { return lines_[t]; }

  template <class Job>
  void run(Job& job) {
    ctx_ = &job;
    call_ = [](void* c, unsigned t) { (*static_cast<Job*>(c))(t); };
    const std::uint64_t number = ++jobs_;
    epoch_.store(number, std::memory_order_seq_cst);
    if (sleepers_.load(std::memory_order_seq_cst) > 0) epoch_.notify_all();
    job(0);
    for (unsigned t = 1; t < size_; ++t)
      wait_until([&] { return lines_[t].done.load(std::memory_order_acquire) >= number; });
  }

 private:
  void stop() noexcept {
    stop_.store(true, std::memory_order_seq_cst);
    epoch_.fetch_add(1, std::memory_order_seq_cst);
    epoch_.notify_all();
    for (auto& h : helpers_) h.join();
    helpers_.clear();
  }

  void helper(unsigned me) {
    std::uint64_t seen = 0;
    for (;;) {
      std::uint64_t now = epoch_.load(std::memory_order_acquire);
      for (int s = 0; s < 4096 && now == seen; ++s) {
        spin_pause();
        now = epoch_.load(std::memory_order_acquire);
      }
      if (now == seen) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
        while (now == seen && std::chrono::steady_clock::now() < until) {
          std::this_thread::yield();
          now = epoch_.load(std::memory_order_acquire);
        }
      }
      while (now == seen) {
        sleepers_.fetch_add(1, std::memory_order_seq_cst);
        if (epoch_.load(std::memory_order_seq_cst) == seen) epoch_.wait(seen, std::memory_order_acquire);
        sleepers_.fetch_sub(1, std::memory_order_seq_cst);
        now = epoch_.load(std::memory_order_acquire);
      }
      if (stop_.load(std::memory_order_acquire)) return;
      seen = now;
      call_(ctx_, me);
      lines_[me].done.store(now, std::memory_order_release);
    }
  }

  const unsigned size_;
  std::vector<Line> lines_;
  std::vector<std::thread> helpers_;
  std::uint64_t jobs_ = 0;
  // The job: written by the caller before the epoch's store (release).
  void* ctx_ = nullptr;
  void (*call_)(void*, unsigned) = nullptr;
  alignas(64) std::atomic<std::uint64_t> epoch_{0};
  std::atomic<bool> stop_{false};
  alignas(64) std::atomic<unsigned> sleepers_{0};
};

// One thread's share of the particles and pairs (see the top of this file).
template <int D>
struct ThreadShare {
  using V = Vec<D>;
  using S = Spin<D>;
  std::uint32_t p0 = 0, p1 = 0;  // its particles [p0, p1)
  std::size_t k0 = 0, k1 = 0;    // the list pairs whose i is one of them (the list is sorted by i)
  std::size_t q0 = 0, q1 = 0;    // their entries of the near-wall list (built in particle order)
  // Its cross pairs in list order: [0, n_in) those whose j is here (i in an
  // earlier range), [n_in, size) those whose i is here (j in a later range).
  std::size_t n_in = 0;
  std::vector<std::uint32_t> k;       // list index
  std::vector<std::uint32_t> gi, gj;  // the particles
  std::vector<std::uint32_t> bi, bj;  // their places in the boundary buffers
  std::vector<std::array<Real, 2>> cap;
  std::vector<V> xi;  // this thread's copy of their springs
  std::vector<V> force;
  std::vector<S> tq;
  std::vector<std::uint32_t> touch;  // scratch: touching cross pairs
  std::vector<std::uint32_t> tk;     // scratch: touching internal pairs
  // Its particles in the boundary set, and their places there.
  std::vector<std::uint32_t> pub_p, pub_b;
  // What the job tallies (read by thread 0 after the job).
  Real worst = 0;
  std::uint64_t limited = 0;
};

// The team and the partition of one list (list_epoch_).
template <int D>
struct Threading {
  using V = Vec<D>;
  using S = Spin<D>;
  explicit Threading(unsigned threads) : team(threads), share(threads) {}
  StepTeam team;
  std::uint64_t epoch = ~std::uint64_t{0};  // the list this partition was cut for
  std::vector<ThreadShare<D>> share;
  // The boundary buffers: the particles that some cross pair reads, their
  // fixed properties, and their state (position, velocity, spin) by parity.
  std::vector<Real> radius, inv_mass, lever;
  std::vector<V> x[2], v[2];
  std::vector<S> w[2];
};

}  // namespace detail

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::run_threaded(std::uint64_t steps) {
  using detail::Threading;
  using detail::ThreadShare;
  const unsigned T = options_.threads;
  if (team_.team == nullptr || static_cast<Threading<D>*>(team_.team)->share.size() != T) {
    team_.reset();
    team_.team = new Threading<D>(T);
    team_.drop = [](void* p) noexcept { delete static_cast<Threading<D>*>(p); };
  }
  Threading<D>& th = *static_cast<Threading<D>*>(team_.team);
  const std::size_t n = bodies_.radius.size();
  const Real dt = options_.dt, inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  const Real step_dt = dt, half_dt = 0.5 * dt;
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(options_.gravity.data()).template head<D>();
  const bool gravity = !g.isZero(0.0);
  const std::uint32_t interval = options_.check_interval;

  // The partition of the current list (after each build).
  const auto partition = [&] {
    const std::size_t n_pairs = list_.pair_i.size();
    const std::uint32_t* const pi = list_.pair_i.data();
    const std::uint32_t* const pj = list_.pair_j.data();
    // Cut by work: a particle's integration and walls, and its pairs.
    std::vector<std::uint64_t> cost(n + 1, 0);
    for (std::size_t p = 0; p < n; ++p) cost[p + 1] = 4;
    for (std::size_t k = 0; k < n_pairs; ++k) cost[pi[k] + 1] += 2;
    for (std::size_t p = 0; p < n; ++p) cost[p + 1] += cost[p];
    std::vector<std::uint32_t> cut(T + 1, 0);
    cut[T] = static_cast<std::uint32_t>(n);
    for (unsigned t = 1; t < T; ++t) {
      const std::uint64_t target = cost[n] * t / T;
      const auto at = std::lower_bound(cost.begin(), cost.end(), target) - cost.begin();
      cut[t] = std::max(cut[t - 1], static_cast<std::uint32_t>(std::min<std::size_t>(static_cast<std::size_t>(at), n)));
    }
    std::vector<std::uint32_t> owner(n);
    for (unsigned t = 0; t < T; ++t)
      for (std::uint32_t p = cut[t]; p < cut[t + 1]; ++p) owner[p] = t;
    // The boundary set, in particle order.
    std::vector<std::int32_t> place(n, -1);
    for (std::size_t k = 0; k < n_pairs; ++k)
      if (owner[pi[k]] != owner[pj[k]]) place[pi[k]] = place[pj[k]] = 0;
    th.radius.clear();
    th.inv_mass.clear();
    th.lever.clear();
    for (auto& s : th.share) {
      s.pub_p.clear();
      s.pub_b.clear();
      s.k.clear();
      s.gi.clear();
      s.gj.clear();
      s.bi.clear();
      s.bj.clear();
      s.cap.clear();
    }
    for (std::size_t p = 0; p < n; ++p) {
      if (place[p] < 0) continue;
      place[p] = static_cast<std::int32_t>(th.radius.size());
      th.radius.push_back(bodies_.radius[p]);
      th.inv_mass.push_back(bodies_.inv_mass[p]);
      th.lever.push_back(bodies_.lever[p]);
      auto& s = th.share[owner[p]];
      s.pub_p.push_back(static_cast<std::uint32_t>(p));
      s.pub_b.push_back(static_cast<std::uint32_t>(place[p]));
    }
    const std::size_t nb = th.radius.size();
    for (int par = 0; par < 2; ++par) {
      th.x[par].assign(nb, V::Zero());
      th.v[par].assign(nb, V::Zero());
      th.w[par].assign(nb, S::Zero());
    }
    // Each thread's cross pairs: those it receives (j here) in list order,
    // then those it owns (i here) in list order.
    const auto add = [&](ThreadShare<D>& s, std::size_t k) {
      s.k.push_back(static_cast<std::uint32_t>(k));
      s.gi.push_back(pi[k]);
      s.gj.push_back(pj[k]);
      s.bi.push_back(static_cast<std::uint32_t>(place[pi[k]]));
      s.bj.push_back(static_cast<std::uint32_t>(place[pj[k]]));
      s.cap.push_back(list_.cap[k]);
    };
    for (std::size_t k = 0; k < n_pairs; ++k)
      if (owner[pi[k]] != owner[pj[k]]) add(th.share[owner[pj[k]]], k);
    for (auto& s : th.share) s.n_in = s.k.size();
    for (std::size_t k = 0; k < n_pairs; ++k)
      if (owner[pi[k]] != owner[pj[k]]) add(th.share[owner[pi[k]]], k);
    const std::int32_t* const slot = near_.slot.data();
    std::size_t k = 0, q = 0;
    for (unsigned t = 0; t < T; ++t) {
      auto& s = th.share[t];
      s.p0 = cut[t];
      s.p1 = cut[t + 1];
      s.k0 = k;
      while (k < n_pairs && pi[k] < s.p1) ++k;
      s.k1 = k;
      s.q0 = q;
      for (std::uint32_t p = s.p0; p < s.p1; ++p)
        if (slot[p] >= 0) q = static_cast<std::size_t>(slot[p]) + 1;
      s.q1 = q;
      s.xi.assign(s.k.size(), V::Zero());
      s.force.assign(s.k.size(), V::Zero());
      s.tq.assign(s.k.size(), S::Zero());
      s.touch.resize(s.k.size());
      s.tk.resize(s.k1 - s.k0);
    }
    th.epoch = list_epoch_;
  };

  // The state the job starts from, as the one-thread loop keeps it.
  bool predicted = false;   // this step's predictor already ran
  bool walls_moved = false;  // and this step's walls moved
  Real worst2 = 0;          // the largest displacement the predictor measured
  struct Result {
    std::uint64_t done = 0;
    bool predicted = false, walls_moved = false;
    Real worst2 = 0;
    V lo, hi;
  };
  Result result;  // thread 0's (every thread reaches the same)

  for (std::uint64_t s = 0; s < steps;) {
    if (!walls_moved) move_walls();
    if (!predicted) {
      // The predictor of a step after a health check or at the start of a
      // call: on this thread (once in check_interval steps).
      worst2 = 0;
      V* const x = motion_.x.data();
      V* const v = motion_.v.data();
      S* const w = motion_.w.data();
      const V* const xb = list_.x_build.data();
      for (std::size_t p = 0; p < n; ++p) {
        if constexpr (Kind == IntegratorKind::Gear) {
          x[p] += motion_.d1[p] + motion_.d2[p] + motion_.d3[p] + motion_.d4[p];
          motion_.d1[p] += 2 * motion_.d2[p] + 3 * motion_.d3[p] + 4 * motion_.d4[p];
          motion_.d2[p] += 3 * motion_.d3[p] + 6 * motion_.d4[p];
          motion_.d3[p] += 4 * motion_.d4[p];
          v[p] = motion_.d1[p] * inv_dt;
          if constexpr (Friction) {
            motion_.s1[p] += 2 * motion_.s2[p] + 3 * motion_.s3[p] + 4 * motion_.s4[p];
            motion_.s2[p] += 3 * motion_.s3[p] + 6 * motion_.s4[p];
            motion_.s3[p] += 4 * motion_.s4[p];
            w[p] = motion_.s1[p] * inv_dt;
          }
        } else {
          const V vp = v[p] + motion_.acc[p] * half_dt;
          const V xp = x[p] + vp * step_dt;
          v[p] = vp;
          x[p] = xp;
          if constexpr (Friction) w[p] += motion_.wacc[p] * half_dt;
        }
        worst2 = std::max(worst2, (x[p] - xb[p]).squaredNorm());
      }
    }
    if (needs_rebuild(worst2)) build_neighbours();
    if (th.epoch != list_epoch_) partition();

    // This job: to the next health check or the end of the call, unless the
    // list must be rebuilt first.
    const std::uint64_t to_check = interval - step_ % interval;
    const std::uint64_t job_steps = std::min<std::uint64_t>(steps - s, to_check);
    // The boundary particles of the first step, and the threads' copies of
    // their cross pairs' springs.
    const std::uint64_t base = th.team.line(0).step.load(std::memory_order_relaxed);
    {
      const int par = static_cast<int>(base & 1);
      for (auto& sh : th.share) {
        for (std::size_t a = 0; a < sh.pub_p.size(); ++a) {
          th.x[par][sh.pub_b[a]] = motion_.x[sh.pub_p[a]];
          th.v[par][sh.pub_b[a]] = motion_.v[sh.pub_p[a]];
          th.w[par][sh.pub_b[a]] = motion_.w[sh.pub_p[a]];
        }
        if constexpr (Friction)
          for (std::size_t m = 0; m < sh.k.size(); ++m) sh.xi[m] = list_.xi[sh.k[m]];
        sh.worst = 0;
        sh.limited = 0;
      }
    }

    const detail::ContactLaw<D, Law, Rule> law0(options_.model, options_.damping_limit, options_.dt, dt);
    const detail::ContactLaw<D, Law, Rule> wall_law0(wall_model(), options_.damping_limit, options_.dt, dt);
    const V lo0 = walls_.lo, hi0 = walls_.hi;
    const unsigned wall_bits = walls_.enabled;
    const Real wall_step = walls_.speed * options_.dt;

    auto job = [&](unsigned t) {
      // Local copies of every value the loops read: through the closure's
      // references the compiler would reload them after each store to the
      // particle arrays (the one-thread loops' note in integrators.hpp).
      const Real l_inv_dt = inv_dt, l_h2 = h2, l_step_dt = step_dt, l_half_dt = half_dt;
      const V l_g = g;
      const bool l_gravity = gravity;
      const std::uint64_t l_job_steps = job_steps;
      const unsigned l_T = T;
      const unsigned l_wall_bits = wall_bits;
      const Real l_wall_step = wall_step;
      ThreadShare<D>& sh = th.share[t];
      detail::StepTeam& team = th.team;
      auto law = law0, cross_law = law0, wall_law = wall_law0;
      Real worst = 0;
      V lo = lo0, hi = hi0;
      const std::uint32_t p0 = sh.p0, p1 = sh.p1;
      const std::size_t k0 = sh.k0, k1 = sh.k1;
      const std::size_t n_cross = sh.k.size(), n_in = sh.n_in;
      // Plain pointers (see the one-thread loops).
      V* const x = motion_.x.data();
      V* const v = motion_.v.data();
      S* const w = motion_.w.data();
      V* const f = motion_.f.data();
      S* const torque = motion_.torque.data();
      const V* const xb = list_.x_build.data();
      const Real* const radius = bodies_.radius.data();
      const Real* const inv_mass = bodies_.inv_mass.data();
      const Real* const inv_inertia = bodies_.inv_inertia.data();
      V* const d1 = motion_.d1.data();
      V* const d2 = motion_.d2.data();
      V* const d3 = motion_.d3.data();
      V* const d4 = motion_.d4.data();
      S* const s1 = motion_.s1.data();
      S* const s2 = motion_.s2.data();
      S* const s3 = motion_.s3.data();
      S* const s4 = motion_.s4.data();
      V* const acc = motion_.acc.data();
      S* const wacc = motion_.wacc.data();
      const std::uint32_t* const pi = list_.pair_i.data();
      const std::uint32_t* const pj = list_.pair_j.data();
      const std::array<Real, 2>* const caps = list_.cap.data();
      V* const springs = list_.xi.data();
      std::uint32_t* const tk = sh.tk.data();
      const detail::ParticleArrays<D> arrays{radius, bodies_.inv_mass.data(), bodies_.lever.data(), v, w, f, torque};
      const detail::PairInputs<D> internal{arrays, x, pi, pj, caps, springs};
      const std::uint32_t* const cgi = sh.gi.data();
      const std::uint32_t* const cgj = sh.gj.data();
      V* const cforce = sh.force.data();
      S* const ctq = sh.tq.data();
      std::uint32_t* const ctouch = sh.touch.data();
      V* const cxi = sh.xi.data();

      // The first pass of the one-thread loop on this range's internal pairs:
      // which touch (into tk; returns their count). It reads this thread's
      // particles only, so it runs before the wait for the others (below).
      // A cross pair (j beyond the range) is never listed and reads nothing
      // of j, whose owner may be moving it.
      const std::size_t k_mixed = n_cross > n_in ? sh.k[n_in] : k1;  // the range's first cross pair
      const auto touch_internal = [&]() __attribute__((always_inline)) {
        std::size_t m = 0;
        // Up to the first cross pair, every pair is internal: the
        // one-thread test as it is; from there on, j is checked.
        for (std::size_t k = k0; k < k_mixed; ++k) {
          const std::uint32_t i = pi[k], j = pj[k];
          const Real r2 = (x[i] - x[j]).squaredNorm();
          const Real dij = radius[i] + radius[j];
          tk[m] = static_cast<std::uint32_t>(k);
          m += r2 >= dij * dij ? 0 : 1;  // as the one-thread test: a NaN distance counts as touching
        }
        for (std::size_t k = k_mixed; k < k1; ++k) {
          const std::uint32_t i = pi[k], j = pj[k];
          const bool inside = j < p1;
          const std::uint32_t jj = inside ? j : i;
          const Real r2 = (x[i] - x[jj]).squaredNorm();
          const Real dij = radius[i] + radius[jj];
          tk[m] = static_cast<std::uint32_t>(k);
          m += (r2 >= dij * dij || !inside) ? 0 : 1;
        }
        return m;
      };

      std::uint64_t count = base;
      Result r;
      std::size_t m_internal = touch_internal();
      for (std::uint64_t q = 0;; ++q) {
        const int par = static_cast<int>(count & 1);
        // 1. The cross pairs, from the boundary buffers of this step.
        {
          const V* const bx = th.x[par].data();
          const Real* const br = th.radius.data();
          const std::uint32_t* const bi = sh.bi.data();
          const std::uint32_t* const bj = sh.bj.data();
          std::size_t m_in = 0, m = 0;
          for (std::size_t c = 0; c < n_cross; ++c) {
            const std::uint32_t i = bi[c], j = bj[c];
            const Real r2 = (bx[i] - bx[j]).squaredNorm();
            const Real dij = br[i] + br[j];
            ctouch[m] = static_cast<std::uint32_t>(c);
            m += r2 >= dij * dij ? 0 : 1;  // as the one-thread test: a NaN distance counts as touching
            if (c + 1 == n_in) m_in = m;
            cforce[c].setZero();
            if constexpr (Friction) ctq[c].setZero();
          }
          const detail::ParticleArrays<D> barrays{br, th.inv_mass.data(), th.lever.data(), th.v[par].data(),
                                                  th.w[par].data(), nullptr, nullptr};
          const detail::PairInputs<D> cross{barrays, bx, bi, bj, sh.cap.data(), cxi};
          std::size_t next = 0;  // the first cross pair whose spring is not yet settled
          const auto emit = [&](std::uint32_t c, std::uint32_t, std::uint32_t, const V& force, const S& tq) {
            if constexpr (Friction) {
              for (; next < c; ++next) cxi[next].setZero();
              ctq[c] = tq;
            }
            next = std::size_t{c} + 1;
            cforce[c] = force;
          };
          // Those received are counted by their owner (the damping-cap count).
          detail::contact_blocks<Law, Friction>(cross_law, cross, ctouch, 0, m_in, worst, emit);
          detail::contact_blocks<Law, Friction>(law, cross, ctouch, m_in, m, worst, emit);
          if constexpr (Friction)
            for (; next < n_cross; ++next) cxi[next].setZero();
        }
        // 2. The sums, in list order.
        for (std::uint32_t p = p0; p < p1; ++p) f[p].setZero();
        if constexpr (Friction)
          for (std::uint32_t p = p0; p < p1; ++p) torque[p].setZero();
        for (std::size_t c = 0; c < n_in; ++c) {
          const std::uint32_t j = cgj[c];
          if constexpr (Friction) torque[j] += radius[j] * ctq[c];
          f[j] -= cforce[c];
        }
        {
          // The internal pairs touching (listed by touch_internal, below),
          // through the one-thread kernel and scatter.
          const std::size_t m = m_internal;
          // Springs of the pairs apart are reset on the way (those of the
          // cross pairs too: the list's copy of them is the one written
          // back at the end of the job).
          std::size_t next = k0;
          detail::contact_blocks<Law, Friction>(
              law, internal, tk, 0, m, worst,
              [&](std::uint32_t k, std::uint32_t i, std::uint32_t j, const V& force, const S& tq) {
                if constexpr (Friction) {
                  for (; next < k; ++next) springs[next].setZero();
                  torque[i] += radius[i] * tq;
                  torque[j] += radius[j] * tq;
                }
                next = std::size_t{k} + 1;
                f[i] += force;
                f[j] -= force;
              });
          if constexpr (Friction)
            for (; next < k1; ++next) springs[next].setZero();
        }
        for (std::size_t c = n_in; c < n_cross; ++c) {
          const std::uint32_t i = cgi[c];
          if constexpr (Friction) torque[i] += radius[i] * ctq[c];
          f[i] += cforce[c];
        }
        wall_contacts_at<Law, Friction, false>(wall_law, worst, sh.q0, sh.q1, lo, hi);

        // The next step's walls (move_walls' additions on this thread's
        // copy). Where they would meet the job ends, and move_walls says so
        // where the one-thread loop does: at the start of the next step,
        // after the fused Verlet predictor (Gear's comes after the walls).
        V nlo = lo, nhi = hi;
        bool met = false;
        if (l_wall_step != 0)
          for (int a = 0; a < D; ++a) {
            if ((l_wall_bits >> (2 * a)) & 1u) nlo[a] += l_wall_step;
            if ((l_wall_bits >> (2 * a + 1)) & 1u) nhi[a] -= l_wall_step;
            if (!(nhi[a] > nlo[a])) met = true;
          }
        // 3. Corrector, and the next predictor unless the job ends here.
        const bool last = q + 1 == l_job_steps || (Kind == IntegratorKind::Gear && met);
        Real moved2 = 0;
        if constexpr (Kind == IntegratorKind::Gear) {
          constexpr Real c0 = kGearCorrector[0], c1 = kGearCorrector[1], c3 = kGearCorrector[3],
                         c4 = kGearCorrector[4];
          for (std::uint32_t p = p0; p < p1; ++p) {
            V a = f[p] * inv_mass[p];
            if (l_gravity) a += l_g;
            const V corr = a * l_h2 - d2[p];
            x[p] += c0 * corr;
            d1[p] += c1 * corr;
            d2[p] += corr;
            d3[p] += c3 * corr;
            d4[p] += c4 * corr;
            v[p] = d1[p] * l_inv_dt;
            if constexpr (Friction) {
              const S scorr = torque[p] * (inv_inertia[p] * l_h2) - s2[p];
              s1[p] += c1 * scorr;
              s2[p] += scorr;
              s3[p] += c3 * scorr;
              s4[p] += c4 * scorr;
              w[p] = s1[p] * l_inv_dt;
            }
            if (!last) {
              x[p] += d1[p] + d2[p] + d3[p] + d4[p];
              d1[p] += 2 * d2[p] + 3 * d3[p] + 4 * d4[p];
              d2[p] += 3 * d3[p] + 6 * d4[p];
              d3[p] += 4 * d4[p];
              v[p] = d1[p] * l_inv_dt;
              if constexpr (Friction) {
                s1[p] += 2 * s2[p] + 3 * s3[p] + 4 * s4[p];
                s2[p] += 3 * s3[p] + 6 * s4[p];
                s3[p] += 4 * s4[p];
                w[p] = s1[p] * l_inv_dt;
              }
              moved2 = std::max(moved2, (x[p] - xb[p]).squaredNorm());
            }
          }
        } else if (!last) {
          // The fused second half-kick and next predictor of the one-thread loop.
          for (std::uint32_t p = p0; p < p1; ++p) {
            V a = f[p] * inv_mass[p];
            if (l_gravity) a += l_g;
            const V kick = a * l_half_dt;
            const V vp = (v[p] + kick) + kick;
            const V xp = x[p] + vp * l_step_dt;
            v[p] = vp;
            x[p] = xp;
            if constexpr (Friction) {
              const S spin_kick = (torque[p] * inv_inertia[p]) * l_half_dt;
              w[p] = (w[p] + spin_kick) + spin_kick;
            }
            moved2 = std::max(moved2, (xp - xb[p]).squaredNorm());
          }
        } else {
          for (std::uint32_t p = p0; p < p1; ++p) {
            V a = f[p] * inv_mass[p];
            if (l_gravity) a += l_g;
            acc[p] = a;
            v[p] += a * l_half_dt;
            if constexpr (Friction) {
              const S alpha = torque[p] * inv_inertia[p];
              wacc[p] = alpha;
              w[p] += alpha * l_half_dt;
            }
          }
        }
        if (last) {
          r.done = q + 1;
          break;
        }

        // 4. Hand the next step's boundary particles over, and wait for the others'.
        const int next_par = par ^ 1;
        for (std::size_t a = 0; a < sh.pub_p.size(); ++a) {
          const std::uint32_t p = sh.pub_p[a], b = sh.pub_b[a];
          th.x[next_par][b] = x[p];
          th.v[next_par][b] = v[p];
          th.w[next_par][b] = w[p];
        }
        team.line(t).moved2[next_par] = moved2;
        ++count;
        team.line(t).step.store(count, std::memory_order_release);
        // The next step's first pass while the others finish this one (if
        // the job ends at a list build below, it is not used).
        m_internal = touch_internal();
        Real m2 = 0;
        for (unsigned u = 0; u < l_T; ++u) {
          detail::StepTeam::Line& line = team.line(u);
          if (u != t) detail::wait_until([&] { return line.step.load(std::memory_order_acquire) >= count; });
          m2 = std::max(m2, line.moved2[next_par]);
        }
        // The other threads' particles that this thread's cross pairs read
        // next, asked for all at once (each line comes from another core).
        {
          const V* const px = th.x[next_par].data();
          const V* const pv = th.v[next_par].data();
          const S* const pw = th.w[next_par].data();
          const std::uint32_t* const bi = sh.bi.data();
          const std::uint32_t* const bj = sh.bj.data();
          for (std::size_t c = 0; c < n_cross; ++c) {
            const std::uint32_t b = c < n_in ? bi[c] : bj[c];
            __builtin_prefetch(px + b);
            __builtin_prefetch(pv + b);
            __builtin_prefetch(pw + b);
          }
        }
        if (met || needs_rebuild(m2, nlo, nhi)) {
          r.done = q + 1;
          r.predicted = true;
          r.walls_moved = !met;
          r.worst2 = m2;
          if (!met) {
            lo = nlo;
            hi = nhi;
          }
          break;
        }
        lo = nlo;
        hi = nhi;
      }
      r.lo = lo;
      r.hi = hi;
      sh.worst = worst;
      sh.limited = law.limited + wall_law.limited;
      if (t == 0) result = r;
    };
    th.team.run(job);

    // What the job leaves for the caller's thread.
    for (auto& sh : th.share) {
      worst_overlap_ = std::max(worst_overlap_, sh.worst);
      counters_.damping_limited += sh.limited;
      if constexpr (Friction)
        for (std::size_t m = sh.n_in; m < sh.k.size(); ++m) list_.xi[sh.k[m]] = sh.xi[m];
    }
    counters_.pair_checks += list_.pair_i.size() * result.done;
    walls_.lo = result.lo;
    walls_.hi = result.hi;
    predicted = result.predicted;
    walls_moved = result.walls_moved;
    worst2 = result.worst2;
    s += result.done;
    step_ += result.done;
    counters_.steps += result.done;
    if (step_ % interval == 0) check_health("step");
  }
}

}  // namespace forcenet::dem
