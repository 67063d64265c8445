#include "eta.hpp"

#include <algorithm>
#include <cmath>

namespace compress_demo {

namespace {
// Stages whose cost and relaxation enter the estimate: enough to smooth one
// odd stage, few enough to follow the rise of both with density.
constexpr std::size_t kRecent = 3;
}  // namespace

void TimeLeft::stage_done(std::uint32_t windows, std::uint64_t step, double seconds) {
  recent_.push_back({step, seconds, windows});
  if (recent_.size() > kRecent + 1) recent_.pop_front();
}

double TimeLeft::windows_per_stage() const {
  if (recent_.empty()) return 1;
  double sum = 0;
  for (const auto& m : recent_) sum += m.windows;
  return sum / static_cast<double>(recent_.size());
}

double TimeLeft::steps_left(double box_side, double target_rho, std::uint32_t window, bool stage_finished) const {
  const auto& s = shape_;
  // Every wall moves in at v: a side shrinks by 2 v dt per step (the box is a
  // square or cube). The last stage ends at rho_max.
  const double final_side = std::pow(s.particle_volume / s.rho_max, 1.0 / s.dim);
  const double per_step = 2 * s.wall_speed * s.dt;
  const double compression = per_step > 0 ? std::max(0.0, box_side - final_side) / per_step : 0;
  // Stages after the running one: the targets go up in steps of delta_rho, the last capped at rho_max.
  const double later = std::max(0.0, std::ceil((s.rho_max - target_rho) / s.delta_rho - 1e-9));
  const double windows = windows_per_stage();
  double relaxation = later * windows * static_cast<double>(s.relax_window);
  if (!stage_finished)  // the running stage: at least the window under way
    relaxation += std::max(windows - std::max<double>(window, 1) + 1, 1.0) * static_cast<double>(s.relax_window);
  return compression + relaxation;
}

std::optional<double> TimeLeft::seconds(double box_side, double target_rho, std::uint32_t window, std::uint64_t step,
                                        double seconds_now) const {
  // The rate over the recent stages and the running one: snapshots, the
  // topology of each stage and the denser contact lists all count.
  const Mark from = recent_.size() > 1 ? recent_.front() : start_;
  if (step <= from.step || seconds_now <= from.seconds) return std::nullopt;
  const double rate = static_cast<double>(step - from.step) / (seconds_now - from.seconds);
  const bool finished = !recent_.empty() && recent_.back().step == step;
  return steps_left(box_side, target_rho, window, finished) / rate;
}

}  // namespace compress_demo
