// The paper's compression-and-relaxation protocol (Sec. III): walls move in
// at v0 until the packing fraction has grown by delta_rho, stop, and the
// system relaxes until the kinetic energy's fluctuation over a window falls
// below a fraction of its mean; then a snapshot. Presets for the paper's
// systems, and checkpoints that make an interrupted run resumable bit for bit.
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/packing.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/topology/contact_network.hpp"

namespace forcenet::dem {

struct ProtocolOptions {
  Real delta_rho = 0.02;         // compression step in packing fraction
  Real rho_max = 0.9;            // stop after the stage that reaches this
  Real mean_force_cap = std::numeric_limits<Real>::infinity();  // ... or when <F> passes this
  Real wall_speed = 0;           // v0 in d_ave / tau_c (each wall moves in at this speed)
  std::uint64_t relax_window = 150000;  // steps per kinetic-energy window (paper: 1.5e5)
  std::uint32_t ke_sample_interval = 100;  // steps between kinetic-energy samples in a window
  Real ke_fluctuation = 0.1;     // relaxed when std(KE) <= this * mean(KE) over a window ...
  // ... or when mean(KE) per particle is below this (a fully arrested packing
  // only has round-off left, whose relative fluctuation never settles).
  Real ke_floor = 1e-24;
  std::uint32_t max_relax_windows = 40;  // give up relaxing after this many windows (reported)
  // Refinement of the jamming jump (docs/data/README.md, "Refined rho_J"); 0: off.
  // With a step d > 0 the protocol remembers, of every pair of consecutive
  // stages, the one where Z_all = 2C/N rises most steeply (the steepest-rise
  // estimator of rho_J, applied to this realization alone), with the state at
  // its lower end. After the last stage it measures, on copies of that state
  // (the main trajectory is not touched), with the stage's compression and
  // relaxation rule and the jammed test "Z_all at least halfway from the
  // lower stage's value to the upper stage's":
  //  - probes: the stage itself stopped early, compressing from the lower
  //    stage straight to lower target + j d (bisection over j): where the
  //    main protocol's jump lies, to d;
  //  - steps: sub-stages of d one after the other (a finer protocol), until
  //    one is jammed, at most one stage spacing past the upper stage.
  // The presets set 0.0025.
  Real refine_step = 0;
};

// One protocol stage's outcome.
struct StageResult {
  std::size_t stage = 0;          // 0, 1, ...
  Real target_rho = 0;
  Real rho = 0;
  std::uint64_t compression_steps = 0, relaxation_steps = 0, total_steps = 0;
  std::uint32_t relax_windows = 0;
  bool relaxed = false;           // the criterion was met (else max_relax_windows ran out)
  Real kinetic_energy = 0;        // at the snapshot
  Real ke_mean = 0, ke_std = 0;   // over the last window
  std::size_t contacts = 0, wall_contacts = 0;
  Real mean_contact_number = 0;   // 2 contacts / N (particle-particle only)
  Real mean_force = 0;            // mean total particle-particle contact force
  Real pressure = 0;              // mean over walls of normal force / wall area (length in 2D)
  double wall_seconds = 0;        // this stage
  bool last = false;              // the protocol stops after this stage
  topology::ContactNetwork network;
};

// One measurement-only sub-stage of the refinement (no snapshot is kept).
struct SubStageResult {
  std::size_t sub_stage = 0;      // j: its target is the lower stage's target + j * step (the last step: capped)
  bool probe = false;             // true: compressed from the lower stage in one go; false: a step after step j - 1
  Real target_rho = 0, rho = 0;
  std::uint64_t compression_steps = 0, relaxation_steps = 0;
  std::uint64_t total_steps = 0;  // the branch's own step count (it starts at the lower stage's)
  std::uint32_t relax_windows = 0;
  bool relaxed = false;
  Real kinetic_energy = 0;
  std::size_t contacts = 0, wall_contacts = 0;
  Real mean_contact_number = 0;   // Z_all = 2 contacts / N
  Real mean_force = 0, pressure = 0;
  bool jammed = false;            // mean_contact_number >= Refinement::z_half
  double wall_seconds = 0;        // NaN after a checkpoint is loaded: it does not keep measured times
};

// Where one realization jammed, to the refinement step.
struct Refinement {
  Real step = 0;                   // the refine_step it was made with
  bool watched = true;             // false: resumed from a checkpoint made without refinement (no bracket known)
  // The bracket: the consecutive stages with the steepest rise of Z_all.
  bool bracketed = false;          // false: fewer than two stages, or Z_all never rose
  std::size_t lo_stage = 0, hi_stage = 0;
  Real lo_target = 0, hi_target = 0, lo_rho = 0, hi_rho = 0, lo_z = 0, hi_z = 0;
  Real z_half = 0;                 // the jammed test: Z_all >= (lo_z + hi_z) / 2
  bool done = false;               // the sub-stages ran
  std::vector<SubStageResult> sub_stages;  // the probes, then the steps
  // The main protocol's jump from the probes: the largest unjammed and the
  // smallest jammed packing fraction among the lower stage, the probes and
  // the upper stage (one step apart once the bisection is done).
  Real refined_lo = 0, refined_hi = 0;
  // The finer protocol's jump from the steps: the last unjammed and the first
  // jammed step; fine_jammed false when no step jammed (fine_lo is then the
  // last step's rho).
  bool fine_jammed = false;
  Real fine_lo = 0, fine_hi = 0;
  std::string note;                // why there is no refinement, or what stopped it
  Real rho_j() const { return 0.5 * (refined_lo + refined_hi); }
  Real fine_rho_j() const { return 0.5 * (fine_lo + fine_hi); }
};

// Refinement as CSV text (compress-demo's run-rr/refine.csv, docs/data/README.md):
// one row per sub-stage (kind probe or step), each with the bracket's and the
// results' columns; a header alone when there is no sub-stage.
std::string refinement_csv(const Refinement& r);

// A paper system: "2d-hertz", "2d-linear", "3d-hertz"; size "small" (25x25,
// 10^3) or "paper" (50x50, 20^3).
struct Preset {
  std::string name;
  std::string size;
  int dim = 2;
  NormalLaw law = NormalLaw::Hertz;
  PackingSpec packing;
  ModelSpec model;
  // Velocity Verlet: Gear's predictor-corrector is unstable at the paper's dt
  // once the packing is dense (docs/dem.md, "Stability").
  IntegratorKind integrator = IntegratorKind::Verlet;
  Real dt = 0.02;
  ProtocolOptions protocol;
};
Preset make_preset(const std::string& name, const std::string& size, std::uint64_t seed);

// Where a running stage is, for progress reports and heartbeats.
struct ProtocolProgress {
  std::size_t stage = 0;           // while refining: the bracket's upper stage
  std::size_t sub_stage = 0;       // 0: a main stage; else the refinement's sub-stage under way
  Real target_rho = 0;
  bool relaxing = false;           // false: the walls are moving in
  std::uint32_t window = 0;        // while relaxing: the window under way (1-based)
  std::uint64_t step = 0;          // total steps so far
  std::uint64_t stage_steps = 0;   // steps of this stage so far
  Real rho = 0;                    // packing fraction now, of the copy under way while refining
};

template <int D>
class CompressionProtocol {
public:
  // Builds the simulation from the packing (walls on every face).
  CompressionProtocol(const SimulationOptions& sim_options, const Packing& packing, const ProtocolOptions& options);

  bool done() const noexcept { return done_; }
  std::size_t stage() const noexcept { return stage_; }
  Real next_target() const;
  Simulation<D>& simulation() noexcept { return sim_; }
  const Simulation<D>& simulation() const noexcept { return sim_; }

  // Compresses to the next target, relaxes, takes the snapshot. Errors from
  // the simulation come back naming the stage.
  StageResult run_stage();

  // Calls `report` at least every `every_steps` steps of a stage (and at
  // each relaxation window's start). It only watches: the trajectory is the
  // same bits with or without it (the runs are cut into pieces, which the
  // simulation does not notice). It may throw to stop the run.
  void set_progress(std::function<void(const ProtocolProgress&)> report, std::uint64_t every_steps);

  // The refinement (options.refine_step > 0): filled in by the last stage's
  // run_stage(); until then bracketed/done say how far it got.
  const Refinement& refinement() const noexcept { return refinement_; }

  // For a run the DEM stopped in a stage (an overload, which its seed
  // repeats): the refinement on the bracket of the stages so far, as the
  // last stage would have run it, typically after load() of the checkpoint of
  // the last completed stage. It works on copies of the state at the
  // bracket's lower end, so the stages and the main simulation stay as they
  // are. Does nothing with refinement off or once it is done.
  void refine_stopped();

  // Protocol position plus the whole simulation state; with refinement on,
  // a block after it with the refinement's state (the bracket so far, the
  // state at its lower end, the sub-stages). With refinement off the bytes
  // are those of a protocol without the option. A checkpoint without that
  // block (made with refinement off) loads, and the refinement then says it
  // lacks the history.
  void save(std::ostream& out) const;
  void load(std::istream& in);

private:
  Simulation<D> sim_;
  ProtocolOptions options_;
  std::int64_t first_index_ = 0;  // target of stage k is (first_index_ + k) * delta_rho, capped at rho_max
  std::size_t stage_ = 0;
  bool done_ = false;
  std::function<void(const ProtocolProgress&)> progress_;
  std::uint64_t progress_every_ = 0;

  // One stage of compression and relaxation of `sim` to `target` (the main
  // stages and the sub-stages alike).
  StageResult advance(Simulation<D>& sim, Real target, std::size_t stage, std::size_t sub_stage);
  void refine();

  // Refinement state (refine_step > 0).
  bool history_ = true;            // every stage so far was seen (false after loading a checkpoint without it)
  bool has_prev_ = false;          // the previous stage's values below
  Real prev_target_ = 0, prev_rho_ = 0, prev_z_ = 0;
  Real best_slope_ = 0;
  std::string best_state_;         // save_state() at the bracket's lower end
  Refinement refinement_;
};

extern template class CompressionProtocol<2>;
extern template class CompressionProtocol<3>;

}  // namespace forcenet::dem
