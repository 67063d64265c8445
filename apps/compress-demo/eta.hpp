// compress-demo's time left: the measured cost of the last stage (seconds
// per step, snapshots and topology included) times the steps the protocol
// still needs (the walls' remaining travel, stage by stage, and relaxation
// windows estimated from those the recent stages needed). docs/dem.md ("Progress and time left") gives its
// measured error.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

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

class TimeLeft {
public:
  // step: where this command starts (a resumed run starts past 0).
  TimeLeft(const ProtocolShape& shape, std::uint64_t step) : shape_(shape), start_{step, 0, 0} {}

  // A stage ended after `windows` relaxation windows, at `step` (total) and
  // `seconds` since the start of this command.
  void stage_done(std::uint32_t windows, std::uint64_t step, double seconds);

  // Seconds left, from now: the box side now, the running stage's target
  // and where it is (window 0 while compressing, else the window under way;
  // right after a stage has ended: its target, windows and finished = true).
  // Empty until a cost has been measured.
  std::optional<double> seconds(double box_side, double target_rho, std::uint32_t window, bool finished,
                                std::uint64_t step, double seconds_now) const;

private:
  struct Mark {
    std::uint64_t step;
    double seconds;
    std::uint32_t windows;
  };
  double side_at(double rho) const;
  double windows_per_stage() const;
  // Seconds per step (empty when nothing has been measured yet).
  std::optional<double> cost(std::uint64_t step, double seconds_now) const;

  ProtocolShape shape_;
  Mark start_;
  std::deque<Mark> recent_;  // the last few stage ends
};

}  // namespace compress_demo
