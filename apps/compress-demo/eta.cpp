#include "eta.hpp"

#include <algorithm>
#include <cmath>

namespace compress_demo {

namespace {
// Stages whose cost and windows enter the measured values: enough to smooth
// one odd stage, few enough to follow their drift with density.
constexpr std::size_t kRecent = 3;
// Dilute stages in the line c0(rho): the dilute cost doubles between
// rho0 and jamming (more pairs within the skin, more collisions).
constexpr std::size_t kDiluteFit = 6;

// Least-squares line y = a + b (x - x0) through the points; b = 0 with one point.
struct Line {
  double x0 = 0, a = 0, b = 0;
};
Line fit_line(const std::vector<std::pair<double, double>>& pts) {
  Line l;
  if (pts.empty()) return l;
  for (const auto& [x, y] : pts) {
    l.x0 += x;
    l.a += y;
  }
  l.x0 /= static_cast<double>(pts.size());
  l.a /= static_cast<double>(pts.size());
  double sxx = 0, sxy = 0;
  for (const auto& [x, y] : pts) {
    sxx += (x - l.x0) * (x - l.x0);
    sxy += (x - l.x0) * (y - l.a);
  }
  if (sxx > 0) l.b = sxy / sxx;
  return l;
}
}  // namespace

JammingPriors jamming_priors(int dim) {
  // rho_j: frictional packings (mu = 0.5 here) jam between random loose and
  // random close packing, near the loose end (2D disks ~0.77-0.84, 3D
  // spheres ~0.55-0.64); the low end is taken, since jamming early means a
  // longer estimate. z_j = d + 1, the isostatic contact number with
  // friction; z_rise the prefactor of Z - Z_c ~ (phi - phi_c)^(1/2)
  // (O'Hern et al., PRE 68, 011306, 2003). Windows: the mean over the small
  // runs' jammed stages (2-4 by preset). contact_cost: one contact per
  // particle costs about what a particle's whole dilute step does (measured
  // 0.6-1.6x, median 1.24). Central values rather than long ones: three
  // long choices multiplied to 2x in 3D, and rho_j already errs long.
  // Sources and measurements: docs/dem.md.
  if (dim == 3) return {0.55, 4.0, 7.7, 2.0, 1.0, 3.0, 1.25};
  return {0.78, 3.0, 3.5, 1.5, 1.0, 3.0, 1.25};
}

TimeLeft::TimeLeft(const ProtocolShape& shape, std::uint64_t step)
    : shape_(shape), priors_(jamming_priors(shape.dim)), last_step_(step) {}

TimeLeft::Model TimeLeft::model() const { return model_at(stages_.empty() ? 0 : stages_.back().rho); }

void TimeLeft::stage_done(std::uint32_t windows, std::uint64_t step, double seconds, double rho, double z) {
  Stage s{};
  s.steps = step > last_step_ ? step - last_step_ : 0;
  s.seconds = seconds - last_seconds_;
  s.rho = rho;
  s.z = z;
  // Z over the stage: rising from the last stage's value while the walls
  // move, then at its final value through the relaxation windows.
  const double relax = std::min<double>(static_cast<double>(windows) * static_cast<double>(shape_.relax_window),
                                        static_cast<double>(s.steps));
  const double total = static_cast<double>(s.steps);
  s.z_mean = total > 0 ? ((total - relax) * 0.5 * (last_z_ + z) + relax * z) / total : z;
  s.windows = windows;
  s.jammed = z >= priors_.jammed_z;
  stages_.push_back(s);
  last_step_ = step;
  last_seconds_ = seconds;
  last_z_ = z;
}

double TimeLeft::side_at(double rho) const { return std::pow(shape_.particle_volume / rho, 1.0 / shape_.dim); }

TimeLeft::Model TimeLeft::model_at(double rho_now) const {
  Model m;
  // c0: a line in rho through the recent dilute stages.
  std::vector<std::pair<double, double>> dilute;
  for (auto it = stages_.rbegin(); it != stages_.rend() && dilute.size() < kDiluteFit; ++it)
    if (!it->jammed && it->steps > 0 && it->seconds > 0)
      dilute.emplace_back(it->rho, it->seconds / static_cast<double>(it->steps));
  if (!dilute.empty()) {
    const Line l = fit_line(dilute);
    m.rho0 = l.x0;
    m.c0_at_rho0 = l.a;
    m.c0_slope = std::max(0.0, l.b);  // the cost does not fall as the packing fills
  } else {
    m.rho0 = rho_now;
  }
  // Jamming: where the run has jammed, else the prior (not before now).
  std::vector<const Stage*> jammed;
  double rho_before = -1;
  for (const Stage& s : stages_) {
    if (s.jammed)
      jammed.push_back(&s);
    else if (jammed.empty())
      rho_before = s.rho;
  }
  m.jammed = !jammed.empty();
  if (m.jammed) {
    const double first = jammed.front()->rho;
    // Between the last dilute stage and the first jammed one.
    m.rho_j = rho_before >= 0 ? 0.5 * (rho_before + first) : first - 0.5 * shape_.delta_rho;
    // Z = z_j + z_rise sqrt(rho - rho_j), through the last jammed stage;
    // z_rise fitted once two stages past the one that jammed exist (that one
    // is caught half-way through the jump), kept within 2x of the prior.
    m.z_rise = priors_.z_rise;
    if (jammed.size() >= 3) {
      std::vector<std::pair<double, double>> pts;
      for (std::size_t k = 1; k < jammed.size(); ++k)
        pts.emplace_back(std::sqrt(std::max(0.0, jammed[k]->rho - m.rho_j)), jammed[k]->z);
      m.z_rise = std::clamp(fit_line(pts).b, 0.5 * priors_.z_rise, 2 * priors_.z_rise);
    }
    const Stage& last = *jammed.back();
    m.z_j = last.z - m.z_rise * std::sqrt(std::max(0.0, last.rho - m.rho_j));
  } else {
    m.rho_j = std::max(priors_.rho_j, rho_now);
    m.z_j = priors_.z_j;
    m.z_rise = priors_.z_rise;
  }
  // c1: what the jammed stages cost beyond c0, per unit of Z.
  std::size_t n = 0;
  double sum = 0;
  for (auto it = jammed.rbegin(); it != jammed.rend() && n < kRecent; ++it) {
    const Stage& s = **it;
    if (s.steps == 0 || !(s.seconds > 0) || !(s.z_mean > 0)) continue;
    const double c0 = m.c0_at_rho0 + m.c0_slope * (std::min(s.rho, m.rho_j) - m.rho0);
    sum += std::max(0.0, (s.seconds / static_cast<double>(s.steps) - c0) / s.z_mean);
    ++n;
  }
  if (n > 0) {
    m.c1 = sum / static_cast<double>(n);
    m.c1_measured = true;
  } else {
    // The prior, in units of the cheapest dilute step this command measured:
    // the cheapest, since another job slows a stage down, never up (on a
    // loaded machine both are dearer: the unit follows).
    double unit = 0;
    for (const Stage& s : stages_)
      if (!s.jammed && s.steps > 0 && s.seconds > 0) {
        const double c = s.seconds / static_cast<double>(s.steps);
        if (unit == 0 || c < unit) unit = c;
      }
    m.c1 = priors_.contact_cost * unit;
  }
  // Windows per stage, dilute and jammed. The stage that jammed relaxes the
  // jump itself (3D small: 7 windows, then 2-3): not a guide to the next.
  auto mean_windows = [&](bool want_jammed, double prior) {
    std::size_t k = 0;
    double w = 0;
    const Stage* first_jammed = jammed.empty() ? nullptr : jammed.front();
    for (auto it = stages_.rbegin(); it != stages_.rend() && k < kRecent; ++it)
      if (it->jammed == want_jammed && &*it != first_jammed) {
        w += it->windows;
        ++k;
      }
    return k > 0 ? w / static_cast<double>(k) : prior;
  };
  m.dilute_windows = mean_windows(false, priors_.dilute_windows);
  m.jammed_windows = mean_windows(true, std::max(priors_.jammed_windows, m.dilute_windows));
  return m;
}

double TimeLeft::contacts_at(const Model& m, double rho) const {
  if (rho < m.rho_j) return 0;
  return std::max(0.0, m.z_j + m.z_rise * std::sqrt(rho - m.rho_j));
}

double TimeLeft::step_cost(const Model& m, double rho, double z) const {
  // Past jamming the pairs that raised c0 are contacts, counted by c1 z.
  const double c0 = m.c0_at_rho0 + m.c0_slope * (std::min(rho, m.rho_j) - m.rho0);
  return std::max(c0, m.c0_at_rho0 > 0 ? 0.5 * m.c0_at_rho0 : 0.0) + m.c1 * z;
}

std::optional<double> TimeLeft::seconds(double box_side, double target_rho, std::uint32_t window, bool finished,
                                        std::uint64_t step, double seconds_now) const {
  const auto& s = shape_;
  const double per_step = 2 * s.wall_speed * s.dt;  // every wall moves in at v: a side shrinks by 2 v dt
  if (!(per_step > 0) || !(s.particle_volume > 0) || !(box_side > 0)) return std::nullopt;
  const double rho_now = s.particle_volume / std::pow(box_side, s.dim);
  Model m = model_at(rho_now);
  // Nothing finished yet: the running stage's cost so far is the dilute cost.
  const bool running_measured = step >= last_step_ + 1000 && seconds_now > last_seconds_;
  const double running_cost =
      running_measured ? (seconds_now - last_seconds_) / static_cast<double>(step - last_step_) : 0;
  if (stages_.empty() && running_measured) {
    m.rho0 = rho_now;
    m.c0_at_rho0 = running_cost;
    m.c0_slope = 0;
    m.c1 = priors_.contact_cost * running_cost;
  }
  if (!(m.c0_at_rho0 > 0)) return std::nullopt;
  const double window_steps = static_cast<double>(s.relax_window);
  auto windows_at = [&](double rho) { return rho >= m.rho_j ? m.jammed_windows : m.dilute_windows; };
  double total = 0;
  if (!finished) {
    const double compression = std::max(0.0, box_side - side_at(target_rho)) / per_step;
    const double relaxation = std::max(windows_at(target_rho) - std::max<double>(window, 1) + 1, 1.0) * window_steps;
    // The stage's cost so far when it is dearer than the model: err long.
    const double cost = std::max(step_cost(m, target_rho, contacts_at(m, target_rho)), running_cost);
    total += (compression + relaxation) * cost;
  }
  // The stages after the running one: targets up by delta_rho, the last at rho_max.
  double rho = target_rho, side = finished ? box_side : side_at(target_rho);
  while (rho < s.rho_max - 1e-12) {
    const double next = std::min(s.rho_max, rho + s.delta_rho);
    const double next_side = side_at(next);
    const double steps = std::max(0.0, side - next_side) / per_step + windows_at(next) * window_steps;
    total += steps * step_cost(m, next, contacts_at(m, next));
    rho = next;
    side = next_side;
  }
  if (!std::isfinite(total)) return std::nullopt;
  return total;
}

}  // namespace compress_demo
