// compress-demo's time left. The cost of a step is modelled as
// c0(rho) + c1 * Z: c0 (neighbour lists, integration, the walls) measured on
// the dilute stages, c1 (the cost of one contact per particle) a prior in
// units of the dilute cost until jammed stages measure it. The contact number of
// the stages ahead comes from the physics of jamming (a prior on rho_J and on
// Z after it, replaced by the run's own values once it has jammed), and the
// relaxation windows per stage from those the stages of the same kind
// (dilute or jammed) needed, with priors until there are some. docs/dem.md
// ("Progress and time left") gives the priors, their sources and the measured
// error.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace compress_demo {

// What fixes the number of steps of the rest of the protocol.
struct ProtocolShape {
  int dim = 2;
  double particle_volume = 0;  // sum of disk areas / sphere volumes
  double wall_speed = 0;       // each wall, d_ave / tau_c
  double dt = 0;               // tau_c
  double delta_rho = 0.02, rho_max = 0.9;
  std::uint64_t relax_window = 0;  // steps per window
};

// The physics priors (docs/dem.md, "Progress and time left", gives sources).
struct JammingPriors {
  double rho_j;           // where a frictional packing jams
  double z_j;             // Z just after jamming (frictional isostatic limit d + 1)
  double z_rise;          // Z - z_j = z_rise * sqrt(rho - rho_j) above jamming
  double jammed_z;        // a stage ending with Z at or above this has jammed
  double dilute_windows;  // relaxation windows per stage before jamming ...
  double jammed_windows;  // ... and after
  double contact_cost;    // c1 / (the cheapest dilute stage's cost per step)
};
JammingPriors jamming_priors(int dim);

class TimeLeft {
public:
  // step: where this command starts (a resumed run starts past 0).
  TimeLeft(const ProtocolShape& shape, std::uint64_t step);

  // A stage ended after `windows` relaxation windows, at `step` (total) and
  // `seconds` since the start of this command, with packing fraction `rho`
  // and mean contact number `z` (particle-particle, 2 C / N).
  void stage_done(std::uint32_t windows, std::uint64_t step, double seconds, double rho, double z);

  // Seconds left, from now: the box side now, the running stage's target
  // and where it is (window 0 while compressing, else the window under way;
  // right after a stage has ended: its target, windows and finished = true).
  // Empty only before anything is measured (the first 1000 steps) or when
  // the shape gives no number of steps.
  std::optional<double> seconds(double box_side, double target_rho, std::uint32_t window, bool finished,
                                std::uint64_t step, double seconds_now) const;

  // What the estimate rests on now (for tests and docs).
  struct Model {
    double c0_at_rho0 = 0, c0_slope = 0;  // seconds per step: c0(rho) = c0_at_rho0 + slope * (rho - rho0)
    double rho0 = 0;
    double c1 = 0;                        // seconds per step per unit of Z
    double rho_j = 0, z_j = 0, z_rise = 0;
    double dilute_windows = 0, jammed_windows = 0;
    bool jammed = false;                  // a stage of this command has jammed
    bool c1_measured = false;
  };
  Model model() const;

  // The model's cost of one step at packing fraction rho with contact number z.
  double step_cost(const Model& m, double rho, double z) const;
  // The model's Z at a packing fraction ahead.
  double contacts_at(const Model& m, double rho) const;

private:
  struct Stage {
    std::uint64_t steps;
    double seconds;
    double rho, z, z_mean;  // z_mean: over the stage's steps
    std::uint32_t windows;
    bool jammed;
  };
  double side_at(double rho) const;
  Model model_at(double rho_now) const;

  ProtocolShape shape_;
  JammingPriors priors_;
  double last_seconds_ = 0;
  std::uint64_t last_step_;
  double last_z_ = 0;
  std::vector<Stage> stages_;
};

}  // namespace compress_demo
