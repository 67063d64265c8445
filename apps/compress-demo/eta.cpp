#include "eta.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

double TimeLeft::side_at(double rho) const { return std::pow(shape_.particle_volume / rho, 1.0 / shape_.dim); }

double TimeLeft::windows_per_stage() const {
  if (recent_.empty()) return 1;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = recent_.size() > kRecent ? 1 : 0; k < recent_.size(); ++k, ++n) sum += recent_[k].windows;
  return sum / static_cast<double>(n);
}

std::optional<double> TimeLeft::cost(std::uint64_t step, double seconds_now) const {
  // Seconds per step of each recent stage.
  std::vector<double> points;
  Mark prev = start_;
  for (const Mark& m : recent_) {
    if (m.step > prev.step && m.seconds > prev.seconds)
      points.push_back((m.seconds - prev.seconds) / static_cast<double>(m.step - prev.step));
    prev = m;
  }
  if (points.empty()) {  // the first stage: what it has cost so far
    if (step <= start_.step || seconds_now <= start_.seconds) return std::nullopt;
    return (seconds_now - start_.seconds) / static_cast<double>(step - start_.step);
  }
  // The last stage's cost. (A line through the recent costs, extrapolated
  // in rho, overshot by 2-3x after jamming, where the cost jumps once and
  // then rises slowly: docs/dem.md.)
  return points.back();
}

std::optional<double> TimeLeft::seconds(double box_side, double target_rho, std::uint32_t window, bool finished,
                                        std::uint64_t step, double seconds_now) const {
  const auto& s = shape_;
  const double per_step = 2 * s.wall_speed * s.dt;  // every wall moves in at v: a side shrinks by 2 v dt
  if (!(per_step > 0)) return std::nullopt;
  const auto c = cost(step, seconds_now);
  if (!c) return std::nullopt;
  const double window_steps = static_cast<double>(s.relax_window);
  const double windows = windows_per_stage();
  double total = 0;
  if (!finished) {
    const double compression = std::max(0.0, box_side - side_at(target_rho)) / per_step;
    const double relaxation = std::max(windows - std::max<double>(window, 1) + 1, 1.0) * window_steps;
    total += (compression + relaxation) * *c;
  }
  // The stages after the running one: targets up by delta_rho, the last at rho_max.
  double rho = target_rho, side = finished ? box_side : side_at(target_rho);
  while (rho < s.rho_max - 1e-12) {
    const double next = std::min(s.rho_max, rho + s.delta_rho);
    const double next_side = side_at(next);
    total += (std::max(0.0, side - next_side) / per_step + windows * window_steps) * *c;
    rho = next;
    side = next_side;
  }
  return total;
}

}  // namespace compress_demo
