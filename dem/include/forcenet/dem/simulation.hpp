// The DEM engine: bidisperse (or any) disks / spheres between flat walls under
// the contact law of contact_model.hpp, integrated by Gear's 5-value
// predictor-corrector or velocity Verlet, with a Verlet neighbour list built
// from cell lists. The force law, friction on/off, zero-force rule and
// integrator are chosen at run time and resolved once, in the constructor, to
// one compiled stepping loop, so no contact branches on the model.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/types.hpp"
#include "forcenet/topology/contact_network.hpp"

namespace forcenet::dem {

enum class IntegratorKind { Gear, Verlet };
std::string integrator_name(IntegratorKind kind);
IntegratorKind parse_integrator(const std::string& name);  // "gear" or "verlet"

// Gear's corrector coefficients for y'' = f(y, y') with 5 values (scaled
// derivatives up to the 4th): c0 = 19/90 (19/120 is the value for forces
// that depend on positions alone), c1 = 3/4, c2 = 1, c3 = 1/2, c4 = 1/12.
// Source: C. W. Gear, Numerical Initial Value Problems in Ordinary
// Differential Equations (1971); Allen & Tildesley, Computer Simulation of
// Liquids (1987), Appendix E, and the note on velocity-dependent forces there.
inline constexpr std::array<Real, 5> kGearCorrector = {19.0 / 90.0, 3.0 / 4.0, 1.0, 1.0 / 2.0, 1.0 / 12.0};

// Bits of SimulationOptions::walls: bit 2*axis is the lower wall of that axis
// (x-, y-, z-), bit 2*axis+1 the upper one. Matches topology::Wall.
inline constexpr unsigned kAllWalls = 0x3f;

struct SimulationOptions {
  ContactModel model;
  IntegratorKind integrator = IntegratorKind::Gear;
  Real dt = 0.02;      // in tau_c
  // Verlet-list skin in d_ave: larger means fewer rebuilds, longer lists.
  // 0.1: dense paper packings run 1.37x faster than at 0.3 (3D; docs/performance.md).
  Real skin = 0.1;
  std::array<Real, 3> gravity = {0, 0, 0};  // acceleration, d_ave / tau_c^2
  unsigned walls = kAllWalls;  // which walls exist (masked to the dimension)
  // Friction (Cundall-Strack spring and tangential damping) at the walls too,
  // when the model has friction; false: walls push along their normal only.
  bool wall_friction = true;
  // The walls' own contact law (make_wall_contact_model, e.g. plexiglass);
  // empty: the walls use `model`, the particles' law (the paper's "same
  // expression", and the default). Its law and zero-force rule must be
  // model's (one compiled loop runs both); every constant and reading may
  // differ.
  std::optional<ContactModel> wall_model;
  // Blow-up detection: stop when an overlap exceeds this fraction of the
  // contact distance r_i + r_j (a mean diameter; 2 r_i for a wall), ...
  Real max_overlap_fraction = 0.25;
  // ... or the kinetic energy per particle exceeds this (m_bar d_ave^2 / tau_c^2;
  // the paper's systems move at ~v0 ~ 1e-4, so 1 means velocities ~ d_ave / tau_c).
  Real max_kinetic_energy_per_particle = 1.0;
  // Stability limit on viscous damping (docs/dem.md, "Stability"): a
  // contact's damping coefficient c (gamma x^nu m_bar) is capped so that
  // c * (inverse effective mass) * dt <= damping_limit, the effective mass
  // including rotation for the tangential part. Where the cap acts the
  // paper's damping would relax the relative velocity within a fraction of
  // one step, which an explicit integrator cannot follow; 0 disables the cap.
  // 0.2 keeps velocity Verlet stable with up to ~6 contacts per particle at
  // the paper's dt (docs/dem.md).
  Real damping_limit = 0.2;
  // Steps between blow-up checks (every run() also checks at its end).
  std::uint32_t check_interval = 64;
  // Start-up check (validate_initial_state): a pair may overlap by at most
  // this fraction of its contact distance r_i + r_j, a particle a wall by this
  // fraction of its diameter. Must lie in [0, max_overlap_fraction].
  Real initial_overlap_tolerance = 0.01;
  // Threads that step this one simulation (docs/dem.md, "Threads"): each
  // owns a contiguous range of particles, computes their pairs, walls and
  // integration, and waits for the others once per step (dem/src/
  // threaded_step.hpp). The result does not depend on it: every particle's
  // force is summed in the same order whatever the count, so 2 gives the
  // same bits as 1. Not part of a checkpoint or a run's fingerprint.
  // 1 .. kMaxThreads; more threads than cores work, but slowly (they wait for
  // each other's time slices).
  unsigned threads = 1;
};

inline constexpr unsigned kMaxThreads = 256;

// The time-step bound of a simulation (docs/dem.md, "Input validation"):
// the largest dt the start-up check accepts and what sets it.
struct TimeStepBound {
  Real dt_max = 0;          // tau_c
  Real elastic = 0;         // 1 / omega at the reference overlap
  Real damping = 0;         // 2 / (largest damping rate), +inf while damping_limit caps it
  Real reference_overlap = 0;  // max_overlap_fraction * smallest diameter
  Real omega = 0;           // sqrt(k_eff / reduced mass): rejected when omega dt > 1
  Real damping_rate = 0;    // largest damping rate (0 while capped): rejected when rate dt > 2
  std::string reason;       // one phrase: which limit and the numbers behind it
};

// Counters for reports and benchmarks.
struct SimulationCounters {
  std::uint64_t steps = 0;
  std::uint64_t neighbour_builds = 0;
  std::uint64_t pair_checks = 0;  // pair-list entries visited by the force loop
  std::uint64_t damping_limited = 0;  // contact evaluations where damping_limit capped a coefficient
};

template <int D>
class Simulation;

namespace detail {
// The choice of the compiled stepping loops from a list of laws; internal to
// dem/src (dispatch_select.hpp), where tests instantiate it for a law of
// their own.
template <int D, class LawList>
struct LawDispatch;
}  // namespace detail

template <int D>
class Simulation {
  static_assert(D == 2 || D == 3, "the DEM runs in 2 or 3 dimensions");

public:
  using V = Vec<D>;
  using S = Spin<D>;

  // The box [lo, hi] (first D components used) bounds the domain; its faces
  // are the walls that options.walls enables. Throws InputError for invalid
  // options (see validate()).
  Simulation(const SimulationOptions& options, const std::array<Real, 3>& lo, const std::array<Real, 3>& hi);

  // Adds a particle; inertia is the moment of inertia about its centre.
  // Particles can only be added before the first step.
  std::uint32_t add_particle(const V& position, const V& velocity, Real radius, Real mass, Real inertia,
                             const S& spin = S::Zero());

  // Checks everything a run needs before its first step and throws InputError
  // with one line naming the offence: no particles, dt above time_step_bound(),
  // a pair overlapping by more than initial_overlap_tolerance (naming the
  // pair), a particle whose centre is outside an enabled wall or that crosses
  // one by more than the tolerance. Does not change the state; run() calls it
  // before the first step, CompressionProtocol when it is built.
  void validate_initial_state() const;
  // The time-step bound of the current particles and model (needs a particle).
  TimeStepBound time_step_bound() const;

  // Advances `steps` time steps. Throws Error on blow-up (NaN, overlap beyond
  // max_overlap_fraction, kinetic-energy explosion) naming the step and a
  // smaller dt to try.
  void run(std::uint64_t steps);

  // Every enabled wall moves inward at this speed (d_ave / tau_c); 0 stops them.
  void set_wall_speed(Real inward_speed) noexcept { walls_.speed = inward_speed; }
  Real wall_speed() const noexcept { return walls_.speed; }

  std::size_t size() const noexcept { return bodies_.size(); }
  const SimulationOptions& options() const noexcept { return options_; }
  std::uint64_t step_count() const noexcept { return step_; }
  Real time() const noexcept { return static_cast<Real>(step_) * options_.dt; }
  V box_lo() const { return walls_.lo; }
  V box_hi() const { return walls_.hi; }
  Real box_volume() const;
  Real particle_volume() const;  // sum of disk areas (2D) or sphere volumes (3D)
  Real packing_fraction() const { return particle_volume() / box_volume(); }

  const V& position(std::size_t p) const { return motion_.x[p]; }
  V velocity(std::size_t p) const;
  S spin(std::size_t p) const;
  Real radius(std::size_t p) const { return bodies_.radius[p]; }
  Real mass(std::size_t p) const { return bodies_.mass[p]; }
  // Translational + rotational; the rotational part is left out when no force
  // depends on the spins (SlipVelocity::Translational everywhere: they are
  // then passive, see spins_count()).
  Real kinetic_energy() const;
  Real kinetic_energy(std::size_t p) const;  // of one particle, the same way
  // Elastic energy stored in the contacts now: normal springs of every
  // touching pair and wall (k_n x^2 / 2 linear, 2 k_n x^(5/2) / 5 Hertz) and
  // the Cundall-Strack springs (k_t x^beta |xi|^2 / 2; for Hertz k_t x^beta
  // changes with the overlap, so this part is not a potential). Springs are
  // known once the run has started. Does not change the state.
  Real potential_energy() const;
  V momentum() const;
  const SimulationCounters& counters() const noexcept { return counters_; }

  // The force network now: every particle with position and radius, every
  // particle-particle contact with overlap > 0 (force = |F_n n + F_t|, normal
  // = F_n, tangential = |F_t|), every wall contact. Does not change the state.
  topology::ContactNetwork snapshot() const;

  // Total normal force on each of the 2D walls (index as topology::Wall), now.
  std::array<Real, 6> wall_forces() const;

  // The whole dynamic state, in a binary format. load_state() requires a
  // Simulation built with the same options and particles and restores it
  // exactly, so that running on gives the same bits as never stopping.
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);

private:
  // The loops (dem/src: force_loop.hpp, wall_contacts.hpp, integrators.hpp).
  template <class Law, bool Friction, ZeroForceRule Rule, bool Record>
  void compute_forces(Real xi_dt);
  // The walls of the near-wall list entries [q_begin, q_end).
  template <class Law, bool Friction, bool Record, class Contact>
  void wall_contacts(Contact& law, Real& worst, std::size_t q_begin, std::size_t q_end);
  template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
  void run_impl(std::uint64_t steps);
  // The threaded stepping loop (options_.threads > 1; threaded_step.hpp):
  // each thread owns a range of particles and steps it, synchronising with
  // the others once per step.
  template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
  void run_threaded(std::uint64_t steps);
  // The walls of the near-wall list entries [q_begin, q_end), the walls at lo and hi.
  template <class Law, bool Friction, bool Record, class Contact>
  void wall_contacts_at(Contact& law, Real& worst, std::size_t q_begin, std::size_t q_end, const V& lo, const V& hi);
  // The loops and law-dependent terms of the model's law, chosen once:
  // select_dispatch() from the library's laws (dispatch_2d.cpp,
  // dispatch_3d.cpp), LawDispatch from any list (dispatch_select.hpp).
  template <int, class>
  friend struct detail::LawDispatch;
  void select_dispatch();
  // Every check of the public constructor but the law's, and no loop chosen
  // (LawDispatch checks the law against its own list, then chooses).
  struct LawUnchecked {};
  Simulation(const SimulationOptions& options, const std::array<Real, 3>& lo, const std::array<Real, 3>& hi,
             LawUnchecked);
  template <class Law>
  Real potential_energy_of() const;
  template <class Law>
  TimeStepBound time_step_bound_of() const;
  void prepare();
  void build_neighbours();
  void build_wall_list();
  // worst2: the largest squared displacement of a particle since the last
  // build (the predictor measures it while it moves the particles).
  bool needs_rebuild(Real worst2) const;
  // The same for the walls at lo and hi (a threaded step's own copy of them).
  bool needs_rebuild(Real worst2, const V& lo, const V& hi) const;
  void move_walls();
  void check_health(const char* where) const;
  [[noreturn]] void blow_up(const std::string& why) const;
  bool wall_enabled(int w) const noexcept { return walls_.has(w); }
  // Whether the spins enter the kinetic energy: with friction, unless no
  // force depends on them (SlipVelocity::Translational at the pairs and at
  // the walls, or walls without friction). Such spins are passive: the
  // translational trajectory is that of a model without rotation, and under
  // a static tangential load (a constant torque) a spin grows without bound,
  // which would keep every stage from relaxing and trip the blow-up check
  // (docs/dem.md, "Readings of the contact law").
  bool spins_count() const noexcept {
    if (!options_.model.friction()) return false;
    return options_.model.slip == SlipVelocity::Full ||
           (options_.wall_friction && wall_model().slip == SlipVelocity::Full);
  }
  // The walls' contact law: options_.wall_model, or the particles' model.
  const ContactModel& wall_model() const noexcept {
    return options_.wall_model ? *options_.wall_model : options_.model;
  }

  // The state, one struct per job. Those that carry dynamic state write and
  // read their part of a checkpoint (checkpoint.cpp); save_state() writes
  // them in this order, which is the order of the checkpoint format:
  // header, Walls, Bodies, Motion, NeighbourList, NearWallList.

  // The box and its walls: which exist, where they are, how fast they move.
  struct Walls {
    unsigned enabled = 0;  // bits as SimulationOptions::walls, masked to the dimension
    V lo, hi;
    Real speed = 0;  // inward, d_ave / tau_c
    bool has(int w) const noexcept { return (enabled >> w) & 1u; }
    void save(std::ostream& out) const;  // speed, lo, hi
    void load(std::istream& in);         // the same, checked; `enabled` is kept
  };

  // Per particle, fixed once added (struct of arrays).
  struct Bodies {
    std::vector<Real> radius, mass, inv_mass, inv_inertia;
    std::vector<Real> lever;  // r^2 / I: the rotational part of the tangential inverse mass
    Real radius_max = 0;      // set when the run starts
    std::size_t size() const noexcept { return radius.size(); }
    void save(std::ostream& out) const;                // radius, mass, inv_inertia
    void load(std::istream& in, std::uint64_t count);  // the same, checked; derives the rest
  };

  // What the integrator advances, per particle: position, velocity, spin,
  // the force and torque it reads, and each method's history.
  struct Motion {
    std::vector<V> x, v, f, acc;  // acc: Verlet's stored acceleration
    std::vector<V> d1, d2, d3, d4;  // Gear: dt^k/k! times the k-th derivative of x
    std::vector<S> w, torque, wacc;  // spin, torque, Verlet's angular acceleration
    std::vector<S> s1, s2, s3, s4;  // Gear on the rotation angle (whose value is never needed)
    void save(std::ostream& out) const;                // x, v, acc, d1..d4, w, wacc, s1..s4
    void load(std::istream& in, std::uint64_t count);  // the same, checked; forces zeroed
  };

  // The Verlet neighbour list (neighbour_list.cpp) and everything the pair
  // loop keeps per list pair.
  struct NeighbourList {
    // Pairs (i < j) sorted by (i, j), with the Cundall-Strack spring of each
    // (zero while not touching).
    std::vector<std::uint32_t> pair_i, pair_j;
    std::vector<V> xi;
    // Damping caps of each list pair, normal and tangential (contact_law.hpp,
    // damping_cap): fixed by the pair's masses, so computed at the build.
    std::vector<std::array<Real, 2>> cap;
    // Positions and walls at the last build.
    std::vector<V> x_build;
    V lo_build, hi_build;
    // Force loop scratch: the list indices of this step's touching pairs.
    std::vector<std::uint32_t> touch_k;
    // Cell list scratch.
    std::vector<std::int32_t> cell_head, cell_next;
    std::vector<std::uint32_t> scratch;
    // Filled only by recorder_ (snapshots): each pair's normal and tangential force.
    std::vector<Real> fn, ft;
    // The springs of the touching pairs (only those carry one).
    void save(std::ostream& out) const;
    // Those springs as the list (pairs and springs only), checked; the list
    // is rebuilt from them (build_neighbours).
    void load(std::istream& in, std::uint64_t count);
  };

  // The particles near enough a wall to touch it before the next neighbour
  // build (walls.cpp), and the wall springs.
  struct NearWallList {
    std::vector<std::uint32_t> particle;
    std::vector<std::uint8_t> mask;          // the walls each is near, bits as Walls::enabled
    std::vector<std::array<Real, 2>> cap;    // damping caps of a near-wall particle against a wall
    std::vector<std::int32_t> slot;          // per particle: its entry in this list, or -1
    std::vector<V> xi;                       // wall springs, indexed particle * 2D + wall
    // Filled only by recorder_ (snapshots), indexed as xi.
    std::vector<Real> fn, ft;
    void save(std::ostream& out) const;                // the wall springs
    void load(std::istream& in, std::uint64_t count);  // the same, checked
  };

  SimulationOptions options_;
  Walls walls_;
  Bodies bodies_;
  Motion motion_;
  NeighbourList list_;
  NearWallList near_;
  std::uint64_t step_ = 0;
  bool prepared_ = false;

  // Largest overlap / contact distance seen since the last health check.
  Real worst_overlap_ = 0;

  SimulationCounters counters_;
  // Incremented by every neighbour build: a threaded step's partition
  // (threaded_step.hpp) belongs to one list.
  std::uint64_t list_epoch_ = 0;
  // The threads of a threaded run and their partition of the particles,
  // kept from one run() call to the next (threaded_step.hpp). Owned; a copy
  // of the Simulation starts without (it makes its own at its first
  // threaded step), so a Simulation stays a plain copyable value.
  struct TeamSlot {
    void* team = nullptr;
    void (*drop)(void*) noexcept = nullptr;
    TeamSlot() = default;
    TeamSlot(const TeamSlot&) noexcept {}
    TeamSlot(TeamSlot&& o) noexcept : team(o.team), drop(o.drop) { o.team = nullptr; }
    TeamSlot& operator=(const TeamSlot& o) noexcept {
      if (this != &o) reset();
      return *this;
    }
    TeamSlot& operator=(TeamSlot&& o) noexcept {
      if (this != &o) {
        reset();
        team = o.team;
        drop = o.drop;
        o.team = nullptr;
      }
      return *this;
    }
    ~TeamSlot() { reset(); }
    void reset() noexcept {
      if (team != nullptr) drop(team);
      team = nullptr;
    }
  };
  TeamSlot team_;
  void (Simulation::*runner_)(std::uint64_t) = nullptr;
  void (Simulation::*forces_)(Real) = nullptr;    // the stepping force loop
  void (Simulation::*recorder_)(Real) = nullptr;  // the same loop, recording per-contact forces
  Real (Simulation::*potential_)() const = nullptr;            // potential_energy_of<Law>
  TimeStepBound (Simulation::*step_bound_)() const = nullptr;  // time_step_bound_of<Law>
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace forcenet::dem
