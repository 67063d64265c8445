// compress-demo's time left (apps/compress-demo/eta.cpp) on synthetic stage
// histories: a run whose cost per step jumps when it jams and whose stages
// then need more relaxation windows. The estimate must see the jump coming
// from its priors, and take the run's own values once they exist.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "eta.hpp"
#include "forcenet/dem/packing.hpp"
#include "forcenet/dem/protocol.hpp"

namespace compress_demo {
namespace {

// A synthetic run: what each stage really costs.
struct Truth {
  double c0 = 5e-6, c0_slope = 2e-5;  // dilute seconds per step, rising with rho
  double c1 = 6e-6;                   // per unit of Z
  double rho_j = 0.80;                // first jammed stage
  double z_j = 3.0, z_rise = 3.5;
  double dilute_windows = 1, jammed_windows = 3;
  double z(double rho) const { return rho + 1e-9 >= rho_j ? z_j + z_rise * std::sqrt(rho - rho_j + 0.01) : 0.05; }
  double windows(double rho) const { return rho + 1e-9 >= rho_j ? jammed_windows : dilute_windows; }
  double cost(double rho) const { return c0 + c0_slope * (std::min(rho, rho_j) - 0.5) + c1 * z(rho); }
};

ProtocolShape shape_2d() {
  ProtocolShape s;
  s.dim = 2;
  s.particle_volume = 500 * std::numbers::pi / 4;
  s.wall_speed = 5e-4;
  s.dt = 0.02;
  s.delta_rho = 0.02;
  s.rho_max = 0.9;
  s.relax_window = 20000;
  return s;
}

double side(const ProtocolShape& s, double rho) { return std::pow(s.particle_volume / rho, 1.0 / s.dim); }

struct StageRecord {
  double rho;
  std::uint64_t step;  // total at its end
  double seconds;      // elapsed at its end
  std::uint32_t windows;
  double z;
};

// Stages from rho 0.5 to rho_max, as the protocol runs them under `truth`.
std::vector<StageRecord> run(const ProtocolShape& s, const Truth& t) {
  std::vector<StageRecord> out;
  const double per_step = 2 * s.wall_speed * s.dt;
  double rho_prev = 0.48, seconds = 0;
  std::uint64_t step = 0;
  for (double rho = 0.5; rho < s.rho_max + 1e-9; rho = std::min(s.rho_max, rho + s.delta_rho)) {
    const auto w = static_cast<std::uint32_t>(t.windows(rho));
    const auto steps =
        static_cast<std::uint64_t>((side(s, rho_prev) - side(s, rho)) / per_step) + w * s.relax_window;
    step += steps;
    seconds += static_cast<double>(steps) * t.cost(rho);
    out.push_back({rho, step, seconds, w, t.z(rho)});
    rho_prev = rho;
    if (rho >= s.rho_max - 1e-12) break;
  }
  return out;
}

// ETA / actual right after stage k, the stages up to k fed to a fresh estimate.
double ratio_after(const ProtocolShape& s, const std::vector<StageRecord>& stages, std::size_t k,
                   TimeLeft* keep = nullptr) {
  TimeLeft eta(s, 0);
  for (std::size_t i = 0; i <= k; ++i)
    eta.stage_done(stages[i].windows, stages[i].step, stages[i].seconds, stages[i].rho, stages[i].z);
  const auto left = eta.seconds(side(s, stages[k].rho), stages[k].rho, stages[k].windows, true, stages[k].step,
                                stages[k].seconds);
  if (keep) *keep = eta;
  EXPECT_TRUE(left.has_value());
  return left.value_or(0) / (stages.back().seconds - stages[k].seconds);
}

TEST(CompressDemoEta, CostJumpAtJammingIsPredictedBeforeIt) {
  const ProtocolShape s = shape_2d();
  const Truth t;
  const auto stages = run(s, t);
  ASSERT_GT(stages.size(), 15u);
  // Most of the time is after jamming: a dilute cost times the steps left
  // would be short by far more than 2x.
  const double dilute_total = stages[2].seconds / static_cast<double>(stages[2].step) *
                              static_cast<double>(stages.back().step - stages[2].step);
  EXPECT_LT(dilute_total / (stages.back().seconds - stages[2].seconds), 0.4);
  // From the priors (rho_J 0.78, Z 3 + 3.5 sqrt, 3 windows, a contact 1.25x
  // the cheapest dilute step, here 1.1x the truth's) every dilute stage's
  // estimate is long, by less than 50 %.
  for (std::size_t k = 1; k < stages.size() - 1 && stages[k].rho < t.rho_j; ++k) {
    const double r = ratio_after(s, stages, k);
    EXPECT_GT(r, 1.0) << "after stage " << k;
    EXPECT_LT(r, 1.5) << "after stage " << k;
  }
}

TEST(CompressDemoEta, MeasuredValuesReplaceThePriors) {
  const ProtocolShape s = shape_2d();
  Truth t;  // far from the priors: jams early, contacts dearer, 2 windows
  t.rho_j = 0.70;
  t.c1 = 2e-5;
  t.jammed_windows = 2;
  t.z_rise = 6;
  const auto stages = run(s, t);
  std::size_t first = 0;
  while (stages[first].rho < t.rho_j - 1e-9) ++first;
  TimeLeft eta(s, 0);
  const double before = ratio_after(s, stages, first - 1, &eta);
  // Before jamming the priors (rho_J 0.78, 3 windows, c1 from the dilute cost) rule.
  EXPECT_FALSE(eta.model().jammed);
  EXPECT_FALSE(eta.model().c1_measured);
  EXPECT_DOUBLE_EQ(eta.model().jammed_windows, 3);
  // c1 is 1.25 times the cheapest dilute stage's cost per step (the first here).
  const double first_cost = stages[0].seconds / static_cast<double>(stages[0].step);
  EXPECT_NEAR(eta.model().c1, 1.25 * first_cost, 1e-9 * first_cost);
  EXPECT_DOUBLE_EQ(eta.model().rho_j, 0.78);
  EXPECT_GT(before, 0.3);  // contacts 3x dearer than the prior, jamming 0.08 early: short, within 3.3x
  // Three jammed stages later, the run's own values.
  const double after = ratio_after(s, stages, first + 2, &eta);
  const auto m = eta.model();
  EXPECT_TRUE(m.jammed);
  EXPECT_TRUE(m.c1_measured);
  EXPECT_NEAR(m.c1, t.c1, 0.1 * t.c1);
  EXPECT_NEAR(m.rho_j, t.rho_j - 0.01, 1e-9);  // between the last dilute and the first jammed stage
  EXPECT_DOUBLE_EQ(m.jammed_windows, 2);
  EXPECT_DOUBLE_EQ(m.dilute_windows, 1);
  EXPECT_NEAR(after, 1.0, 0.1);
}

TEST(CompressDemoEta, JammingNotYetSeenIsStillAhead) {
  // Past the prior's rho_J with no contacts yet: jamming is assumed next,
  // not behind, so the jump stays in the estimate.
  const ProtocolShape s = shape_2d();
  Truth t;
  t.rho_j = 0.86;
  const auto stages = run(s, t);
  std::size_t k = 0;
  while (stages[k + 1].rho < 0.82) ++k;
  TimeLeft eta(s, 0);
  const double r = ratio_after(s, stages, k, &eta);
  EXPECT_NEAR(eta.model().rho_j, stages[k].rho, 1e-12);
  EXPECT_GT(r, 1.0);  // errs long: it jams later than assumed
  EXPECT_LT(r, 2.0);
}

TEST(CompressDemoEta, AnEstimateFromTheFirstThousandSteps) {
  const ProtocolShape s = shape_2d();
  const Truth t;
  TimeLeft eta(s, 0);
  // Nothing measured yet: nothing to say.
  EXPECT_FALSE(eta.seconds(side(s, 0.49), 0.5, 0, false, 0, 0).has_value());
  EXPECT_FALSE(eta.seconds(side(s, 0.49), 0.5, 0, false, 999, 0.01).has_value());
  // A thousand steps in, the running stage's cost with the priors ahead:
  // the jump included, so within 2x of the whole run.
  const auto stages = run(s, t);
  const double c = t.cost(0.5);
  const auto first = eta.seconds(side(s, 0.49) - 1000 * 2 * s.wall_speed * s.dt, 0.5, 0, false, 1000, 1000 * c);
  ASSERT_TRUE(first.has_value());
  EXPECT_GT(*first / stages.back().seconds, 0.5);
  EXPECT_LT(*first / stages.back().seconds, 2.0);
  // Twice the cost per step (a loaded machine): twice the estimate, the
  // prior on contacts being in units of it.
  const auto dear = eta.seconds(side(s, 0.49) - 1000 * 2 * s.wall_speed * s.dt, 0.5, 0, false, 1000, 2000 * c);
  ASSERT_TRUE(dear.has_value());
  EXPECT_NEAR(*dear / *first, 2.0, 1e-9);
  // A shape without wall motion gives no number of steps.
  ProtocolShape still = s;
  still.wall_speed = 0;
  EXPECT_FALSE(TimeLeft(still, 0).seconds(side(s, 0.49), 0.5, 0, false, 1000, 0.01).has_value());
}

TEST(CompressDemoEta, DearRunningStageRaisesTheEstimate) {
  // A running stage that costs more than the model says (a loaded machine,
  // the first contacts) lengthens the estimate: err long.
  const ProtocolShape s = shape_2d();
  const auto stages = run(s, Truth{});
  TimeLeft eta(s, 0);
  for (std::size_t i = 0; i < 3; ++i)
    eta.stage_done(stages[i].windows, stages[i].step, stages[i].seconds, stages[i].rho, stages[i].z);
  const double box = side(s, stages[2].rho) - 0.01;
  const auto cheap = eta.seconds(box, stages[3].rho, 0, false, stages[2].step + 2000, stages[2].seconds + 2000 * 1e-6);
  const auto dear = eta.seconds(box, stages[3].rho, 0, false, stages[2].step + 2000, stages[2].seconds + 2000 * 1e-4);
  ASSERT_TRUE(cheap && dear);
  EXPECT_GT(*dear, *cheap);
}

TEST(CompressDemoEta, DiluteWindowsAreMeasured) {
  ProtocolShape s = shape_2d();
  Truth t;
  t.dilute_windows = 4;
  const auto stages = run(s, t);
  TimeLeft eta(s, 0);
  for (std::size_t i = 0; i < 4; ++i)
    eta.stage_done(stages[i].windows, stages[i].step, stages[i].seconds, stages[i].rho, stages[i].z);
  const auto m = eta.model();
  EXPECT_DOUBLE_EQ(m.dilute_windows, 4);
  EXPECT_DOUBLE_EQ(m.jammed_windows, 4);  // never fewer than the dilute stages needed
  EXPECT_NEAR(m.c0_slope, t.c0_slope, 1e-3 * t.c0_slope);
}

TEST(CompressDemoEta, SlowStartDoesNotInflateTheContactPrior) {
  // The first two stages ran at half speed (another job on the core): the
  // prior on contacts takes the cheapest dilute step, not the first.
  const ProtocolShape s = shape_2d();
  const Truth t;
  const auto plain = run(s, t);
  auto stages = plain;
  double extra = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (i < 2) extra += plain[i].seconds - (i ? plain[i - 1].seconds : 0);
    stages[i].seconds += extra;
  }
  TimeLeft eta(s, 0);
  const double r = ratio_after(s, stages, 5, &eta);
  const double cheapest =
      (stages[2].seconds - stages[1].seconds) / static_cast<double>(stages[2].step - stages[1].step);
  EXPECT_NEAR(eta.model().c1, 1.25 * cheapest, 1e-9 * cheapest);
  EXPECT_GT(r, 1.0);
  EXPECT_LT(r, 1.5);
}

// Real histories: five paper-size 2D Hertz runs of 2026-12-17 (their
// stages.csv, kept in tests/dem/data/eta-2d-hertz-paper: each stage's
// wall_seconds, file writes not included), replayed stage by stage. Recorded
// on a shared machine, so within 2.5x rather than 2x (docs/dem.md gives the
// figures). A fixture of their own, not the page's data (docs/data), whose
// timings change whenever the ensemble is rerun under another load.
TEST(CompressDemoEta, PaperSizeHistoriesWithinAFactorOfTwoAndAHalf) {
  const auto preset = forcenet::dem::make_preset("2d-hertz", "paper", 1);
  const auto packing = forcenet::dem::make_packing(preset.packing);
  ProtocolShape s;
  s.dim = 2;
  for (double r : packing.radius) s.particle_volume += std::numbers::pi * r * r;
  s.wall_speed = preset.protocol.wall_speed;
  s.dt = preset.dt;
  s.delta_rho = preset.protocol.delta_rho;
  s.rho_max = preset.protocol.rho_max;
  s.relax_window = preset.protocol.relax_window;
  for (int run = 1; run <= 5; ++run) {
    // Appended piece by piece: GCC 12 at -O1 warns, wrongly, of an overflow
    // in the one-expression form (-Wstringop-overflow).
    std::string file = FORCENET_SOURCE_DIR;
    file += "/tests/dem/data/eta-2d-hertz-paper/run-0";
    file += std::to_string(run);
    file += ".csv";
    std::ifstream in(file);
    ASSERT_TRUE(in) << file;
    std::string line;
    std::getline(in, line);
    std::vector<StageRecord> stages;
    double elapsed = 0;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream fields(line);
      for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
      ASSERT_GE(f.size(), 15u) << file;
      elapsed += std::stod(f[14]);
      stages.push_back({std::stod(f[2]), std::stoull(f[11]), elapsed, static_cast<std::uint32_t>(std::stoul(f[12])),
                        std::stod(f[3])});
    }
    ASSERT_GT(stages.size(), 15u) << file;
    for (std::size_t k = 0; k + 1 < stages.size(); ++k) {
      if (stages[k].seconds < 0.1 * elapsed) continue;
      const double r = ratio_after(s, stages, k);
      EXPECT_GT(r, 0.5) << file << " after stage " << k;
      EXPECT_LT(r, 2.5) << file << " after stage " << k;
    }
  }
}

}  // namespace
}  // namespace compress_demo
