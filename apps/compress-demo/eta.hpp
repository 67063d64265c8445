// compress-demo's time left: the cost measured so far (steps per second of
// the recent stages) times the steps the protocol still needs (the walls'
// remaining travel, and relaxation windows estimated from those the last
// stages needed). docs/dem.md ("Progress and time left") gives its measured error.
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

  // Seconds left, from now: box side now, the running stage's target and
  // where it is (window = 0 while compressing, else the window under way).
  // Empty until a rate can be measured. Right after a stage has ended, pass
  // its own target and windows: the next stage starts from there.
  std::optional<double> seconds(double box_side, double target_rho, std::uint32_t window, std::uint64_t step,
                                double seconds_now) const;

  // Steps still to run (the model, without the rate).
  double steps_left(double box_side, double target_rho, std::uint32_t window, bool stage_finished) const;

private:
  double windows_per_stage() const;

  ProtocolShape shape_;
  struct Mark {
    std::uint64_t step;
    double seconds;
    std::uint32_t windows;
  };
  std::deque<Mark> recent_;  // the last few stage ends (rate and windows come from them)
  Mark start_;
};

}  // namespace compress_demo
