// The compression protocol: snapshots, determinism, checkpoint and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <vector>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"

using namespace forcenet::dem;

namespace {

// A tiny 2D Hertz system with friction: 60 disks, short windows, to rho 0.84.
struct Tiny {
  SimulationOptions sim;
  Packing packing;
  ProtocolOptions protocol;
};

Tiny tiny(std::uint64_t seed) {
  Preset p = make_preset("2d-hertz", "small", seed);
  p.packing.count = 60;
  p.packing.box_side = 0;
  Tiny t;
  t.packing = make_grid_packing(p.packing);
  const Units u = make_units(MaterialParameters{}, p.law);
  t.sim.model = make_contact_model(p.model, u);
  t.sim.integrator = p.integrator;
  t.sim.dt = p.dt;
  t.protocol = p.protocol;
  // Compress 25x faster than the paper and relax in short windows: a test, not a reproduction.
  t.protocol.wall_speed *= 25;
  t.protocol.relax_window = 2000;
  t.protocol.delta_rho = 0.06;
  t.protocol.rho_max = 0.84;
  return t;
}

std::string text_of(const forcenet::topology::ContactNetwork& net) {
  std::ostringstream s;
  forcenet::io::write_contacts(s, net);
  forcenet::io::write_positions(s, net);
  return s.str();
}

}  // namespace

TEST(DemProtocol, StagesAndSnapshots) {
  const Tiny t = tiny(3);
  CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
  Real last_rho = proto.simulation().packing_fraction();
  std::size_t stages = 0;
  StageResult r;
  while (!proto.done()) {
    r = proto.run_stage();
    ++stages;
    EXPECT_GE(r.rho, r.target_rho);            // walls stop once the target is passed ...
    EXPECT_LT(r.rho, r.target_rho + 1e-3);     // ... within one step of wall travel
    EXPECT_GT(r.rho, last_rho);
    last_rho = r.rho;
    EXPECT_EQ(r.network.particle_count(), 60u);
    EXPECT_TRUE(r.network.has_geometry());
    for (std::size_t c = 0; c < r.network.contact_count(); ++c) {
      const double f = r.network.force(c), fn = r.network.normal_force(c), ft = r.network.tangential_force(c);
      EXPECT_NEAR(f * f, fn * fn + ft * ft, 1e-12 * f * f + 1e-300);
      EXPECT_LE(ft, 0.5 * fn * (1 + 1e-12));  // Coulomb cap
    }
  }
  EXPECT_TRUE(r.last);
  EXPECT_NEAR(r.rho, 0.84, 1e-3);
  EXPECT_GE(stages, 3u);
  // At rho = 0.84, compressed past jamming in this small box, the walls carry load.
  EXPECT_GT(r.wall_contacts, 0u);
  EXPECT_GT(r.mean_contact_number, 2.0);
  EXPECT_GT(r.pressure, 0.0);
}

TEST(DemProtocol, SameSeedSameBitsOtherSeedDiffers) {
  auto final_text = [](std::uint64_t seed) {
    const Tiny t = tiny(seed);
    CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
    StageResult r;
    for (int k = 0; k < 2; ++k) r = proto.run_stage();
    return text_of(r.network);
  };
  const std::string a = final_text(11);
  EXPECT_EQ(a, final_text(11));
  EXPECT_NE(a, final_text(12));
}

TEST(DemProtocol, ResumeGivesSameFinalSnapshot) {
  const Tiny t = tiny(5);
  std::string uninterrupted;
  {
    CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
    StageResult r;
    while (!proto.done()) r = proto.run_stage();
    uninterrupted = text_of(r.network);
  }
  std::stringstream checkpoint;
  {
    CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
    proto.run_stage();
    proto.run_stage();
    proto.save(checkpoint);
    proto.run_stage();  // work done after the checkpoint is lost, as in a kill
  }
  CompressionProtocol<2> resumed(t.sim, t.packing, t.protocol);
  resumed.load(checkpoint);
  EXPECT_EQ(resumed.stage(), 2u);
  StageResult r;
  while (!resumed.done()) r = resumed.run_stage();
  EXPECT_EQ(text_of(r.network), uninterrupted);
  // The dense stages after the checkpoint used the damping limit, whose
  // per-particle constants must be restored bit for bit too.
  EXPECT_GT(resumed.simulation().counters().damping_limited, 0u);
}

TEST(DemProtocol, CheckpointOfOtherRunRejected) {
  const Tiny t = tiny(5);
  std::stringstream checkpoint;
  {
    CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
    proto.run_stage();
    proto.save(checkpoint);
  }
  Tiny other = tiny(5);
  other.sim.dt = 0.01;
  CompressionProtocol<2> proto(other.sim, other.packing, other.protocol);
  EXPECT_THROW(proto.load(checkpoint), forcenet::InputError);
  std::stringstream garbage("not a checkpoint");
  EXPECT_THROW(proto.load(garbage), forcenet::InputError);
}

TEST(DemProtocol, ThreeDimensionalStage) {
  Preset p = make_preset("3d-hertz", "small", 2);
  p.packing.count = 64;
  p.packing.box_side = 0;
  const Packing pk = make_grid_packing(p.packing);
  SimulationOptions so;
  so.model = make_contact_model(p.model, make_units(MaterialParameters{}, p.law));
  so.dt = p.dt;
  so.integrator = p.integrator;
  p.protocol.wall_speed *= 50;
  p.protocol.relax_window = 1000;
  p.protocol.delta_rho = 0.1;
  CompressionProtocol<3> proto(so, pk, p.protocol);
  const StageResult r = proto.run_stage();
  EXPECT_EQ(r.network.dim(), 3);
  EXPECT_EQ(r.network.particle_count(), 64u);
  EXPECT_GE(r.rho, r.target_rho);
}

TEST(DemPresets, PaperSizes) {
  // 3D: 4000 spheres on a 16^3 grid fit the paper's 20^3 box; 2D: 2000 disks
  // need a 45 x 45 grid wider than 50 d_ave (docs/dem.md).
  const Packing p3 = make_grid_packing(make_preset("3d-hertz", "paper", 1).packing);
  EXPECT_EQ(p3.size(), 4000u);
  EXPECT_DOUBLE_EQ(p3.hi[0], 20.0);
  const Packing p2 = make_grid_packing(make_preset("2d-hertz", "paper", 1).packing);
  EXPECT_EQ(p2.size(), 2000u);
  EXPECT_GT(p2.hi[0], 50.0);
  double mean_d = 0, mean_m = 0;
  for (std::size_t i = 0; i < p2.size(); ++i) {
    mean_d += 2 * p2.radius[i] / 2000.0;
    mean_m += p2.mass[i] / 2000.0;
  }
  EXPECT_NEAR(mean_d, 1.0, 1e-12);
  EXPECT_NEAR(mean_m, 1.0, 1e-12);
  EXPECT_THROW(make_preset("2d-foo", "small", 1), forcenet::InputError);
  EXPECT_THROW(make_preset("2d-hertz", "huge", 1), forcenet::InputError);
}

// --- Refinement of the jamming jump (ProtocolOptions::refine_step) -------------

namespace {

// The tiny system with stages of 0.04 to 0.84 and sub-stages of 0.01.
Tiny refined_tiny(std::uint64_t seed, Real step) {
  Tiny t = tiny(seed);
  t.protocol.delta_rho = 0.04;
  t.protocol.refine_step = step;
  return t;
}

struct RunOut {
  std::vector<StageResult> stages;
  std::string state;  // the simulation's state at the end
  Refinement refinement;
};

RunOut run_all(const Tiny& t) {
  CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
  RunOut out;
  while (!proto.done()) out.stages.push_back(proto.run_stage());
  std::ostringstream s;
  proto.simulation().save_state(s);
  out.state = s.str();
  out.refinement = proto.refinement();
  return out;
}

// The bracket computed from the stage results alone: the consecutive pair
// with the steepest rise of Z_all (the estimator the page uses, per realization).
std::size_t steepest_pair(const std::vector<StageResult>& st) {
  std::size_t best = 0;
  double slope = 0;
  for (std::size_t k = 1; k < st.size(); ++k) {
    const double s = (st[k].mean_contact_number - st[k - 1].mean_contact_number) / (st[k].rho - st[k - 1].rho);
    if (s > slope) {
      slope = s;
      best = k;
    }
  }
  return best;
}

}  // namespace

TEST(DemRefinement, PresetsRefineToAnEighthOfAStage) {
  for (const char* name : {"2d-hertz", "2d-linear", "3d-hertz"})
    for (const char* size : {"small", "paper"}) {
      const Preset p = make_preset(name, size, 1);
      EXPECT_DOUBLE_EQ(p.protocol.refine_step, 0.0025) << name << " " << size;
      EXPECT_DOUBLE_EQ(p.protocol.delta_rho / p.protocol.refine_step, 8.0);
    }
  EXPECT_EQ(ProtocolOptions{}.refine_step, 0.0);  // a protocol built by hand: off
}

TEST(DemRefinement, KnownBracketRefinedInside) {
  const RunOut on = run_all(refined_tiny(5, 0.01));
  const Refinement& f = on.refinement;
  ASSERT_TRUE(f.bracketed) << f.note;
  ASSERT_TRUE(f.done) << f.note;
  const std::size_t k = steepest_pair(on.stages);
  ASSERT_GT(k, 0u);
  EXPECT_EQ(f.lo_stage, k - 1);
  EXPECT_EQ(f.hi_stage, k);
  EXPECT_EQ(f.lo_rho, on.stages[k - 1].rho);
  EXPECT_EQ(f.hi_rho, on.stages[k].rho);
  EXPECT_EQ(f.lo_target, on.stages[k - 1].target_rho);
  EXPECT_EQ(f.hi_target, on.stages[k].target_rho);
  EXPECT_EQ(f.z_half, 0.5 * (on.stages[k - 1].mean_contact_number + on.stages[k].mean_contact_number));
  // Probes (the stage from its lower end, stopped at lower target + j 0.01)
  // by bisection over j = 1..3, then steps of 0.01 one after the other.
  ASSERT_FALSE(f.sub_stages.empty());
  std::size_t probes = 0;
  while (probes < f.sub_stages.size() && f.sub_stages[probes].probe) ++probes;
  EXPECT_EQ(probes, 2u);  // bisection of (0, 4): j = 2, then 1 or 3
  EXPECT_EQ(f.sub_stages[0].sub_stage, 2u);
  Real unjammed = f.lo_rho, jammed = f.hi_rho;
  for (std::size_t p = 0; p < probes; ++p) {
    const auto& x = f.sub_stages[p];
    EXPECT_NEAR(x.target_rho, f.lo_target + 0.01 * static_cast<double>(x.sub_stage), 1e-12);
    EXPECT_GE(x.rho, x.target_rho);
    EXPECT_GT(x.rho, f.lo_rho);
    EXPECT_LT(x.rho, f.hi_rho);
    EXPECT_EQ(x.jammed, x.mean_contact_number >= f.z_half);
    // Each probe starts from the lower stage: its step count is the lower stage's plus its own.
    EXPECT_EQ(x.total_steps, on.stages[k - 1].total_steps + x.compression_steps + x.relaxation_steps);
    (x.jammed ? jammed : unjammed) = x.rho;
  }
  if (probes == 2) EXPECT_EQ(f.sub_stages[1].sub_stage, f.sub_stages[0].jammed ? 1u : 3u);
  EXPECT_EQ(f.refined_lo, unjammed);
  EXPECT_EQ(f.refined_hi, jammed);
  EXPECT_LT(f.refined_hi - f.refined_lo, 0.01 + 2e-3);
  // The steps: 1, 2, ... each after the one before, to the first jammed (at
  // most one stage spacing past the upper stage).
  ASSERT_GT(f.sub_stages.size(), probes);
  for (std::size_t j = probes; j < f.sub_stages.size(); ++j) {
    const auto& x = f.sub_stages[j];
    const std::size_t n = j - probes + 1;
    EXPECT_FALSE(x.probe);
    EXPECT_EQ(x.sub_stage, n);
    EXPECT_NEAR(x.target_rho, n == 4 ? f.hi_target : std::min(f.lo_target + 0.01 * static_cast<double>(n), 0.84), 1e-12);
    EXPECT_EQ(x.jammed, x.mean_contact_number >= f.z_half);
    if (j + 1 < f.sub_stages.size()) EXPECT_FALSE(x.jammed);
    EXPECT_EQ(x.total_steps, (n == 1 ? on.stages[k - 1].total_steps : f.sub_stages[j - 1].total_steps) +
                                 x.compression_steps + x.relaxation_steps);
  }
  const auto& last = f.sub_stages.back();
  EXPECT_EQ(f.fine_jammed, last.jammed);
  if (last.jammed) {
    EXPECT_EQ(f.fine_hi, last.rho);
    EXPECT_EQ(f.fine_lo, f.sub_stages.size() - probes >= 2 ? f.sub_stages[f.sub_stages.size() - 2].rho : f.lo_rho);
  } else {
    EXPECT_EQ(f.fine_lo, last.rho);
    EXPECT_FALSE(f.note.empty());
  }
  // The refined rho_J lies inside the stage bracket.
  EXPECT_GT(f.rho_j(), f.lo_rho);
  EXPECT_LT(f.rho_j(), f.hi_rho);
  // Same seed, same refinement (bit for bit but the seconds).
  const RunOut again = run_all(refined_tiny(5, 0.01));
  ASSERT_EQ(again.refinement.sub_stages.size(), f.sub_stages.size());
  EXPECT_EQ(again.refinement.rho_j(), f.rho_j());
  for (std::size_t j = 0; j < f.sub_stages.size(); ++j) {
    EXPECT_EQ(again.refinement.sub_stages[j].rho, f.sub_stages[j].rho);
    EXPECT_EQ(again.refinement.sub_stages[j].contacts, f.sub_stages[j].contacts);
    EXPECT_EQ(again.refinement.sub_stages[j].kinetic_energy, f.sub_stages[j].kinetic_energy);
  }
  // The table: a header and one row per sub-stage.
  const std::string csv = refinement_csv(f);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), f.sub_stages.size() + 1);
  EXPECT_EQ(csv.rfind("sub_stage,kind,target_rho,rho,Z,jammed,", 0), 0u);
}

// The progress records name the sub-stage under way and its copy's packing
// fraction, not the main run's (which sits at its last stage meanwhile).
TEST(DemRefinement, ProgressReportsTheCopyUnderWay) {
  const Tiny t = refined_tiny(5, 0.01);
  CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
  std::vector<ProtocolProgress> seen;
  proto.set_progress([&](const ProtocolProgress& p) { seen.push_back(p); }, 500);
  std::vector<StageResult> stages;
  while (!proto.done()) stages.push_back(proto.run_stage());
  const Refinement& f = proto.refinement();
  ASSERT_TRUE(f.done) << f.note;
  std::size_t main = 0, refining = 0;
  for (const auto& p : seen) {
    if (p.sub_stage == 0) {
      ++main;
      ASSERT_LT(p.stage, stages.size());
      // A main stage's record lies between the stage before and its own end.
      EXPECT_LE(p.rho, stages[p.stage].rho + 1e-12);
      if (p.stage > 0) EXPECT_GE(p.rho, stages[p.stage - 1].rho - 1e-12);
    } else {
      ++refining;
      // A copy starts at the bracket's lower stage and goes no further than a
      // stage spacing past the upper one; the main run ended at its last stage.
      EXPECT_GE(p.rho, f.lo_rho - 1e-12);
      EXPECT_LE(p.rho, std::min(f.hi_rho + t.protocol.delta_rho, stages.back().rho) + 1e-9);
      EXPECT_LT(p.rho, stages.back().rho) << "a refinement record carries the main run's rho";
    }
  }
  EXPECT_GT(main, 0u);
  EXPECT_GT(refining, 0u);
}

TEST(DemRefinement, MainTrajectoryUnchangedBitForBit) {
  const RunOut off = run_all(refined_tiny(5, 0));
  const RunOut on = run_all(refined_tiny(5, 0.01));
  ASSERT_FALSE(on.refinement.sub_stages.empty());
  EXPECT_FALSE(off.refinement.bracketed);
  EXPECT_TRUE(off.refinement.sub_stages.empty());
  ASSERT_EQ(off.stages.size(), on.stages.size());
  for (std::size_t k = 0; k < off.stages.size(); ++k) {
    EXPECT_EQ(text_of(off.stages[k].network), text_of(on.stages[k].network)) << "stage " << k;
    EXPECT_EQ(off.stages[k].total_steps, on.stages[k].total_steps);
    EXPECT_EQ(off.stages[k].kinetic_energy, on.stages[k].kinetic_energy);
  }
  EXPECT_EQ(off.state, on.state);
}

TEST(DemRefinement, OffWritesTodaysCheckpoint) {
  // refine_step = 0: the checkpoint is the protocol header and the simulation
  // state, nothing after it (the format before the option existed).
  const Tiny t = refined_tiny(5, 0);
  CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
  proto.run_stage();
  proto.run_stage();
  std::ostringstream full, sim;
  proto.save(full);
  proto.simulation().save_state(sim);
  const std::string f = full.str(), s = sim.str();
  ASSERT_GT(f.size(), s.size());
  EXPECT_EQ(f.size(), 8 + 8 + 8 + 1 + s.size());
  EXPECT_EQ(f.substr(0, 8), "FNDEMPR1");
  EXPECT_EQ(f.substr(f.size() - s.size()), s);
}

TEST(DemRefinement, ResumedRunRefinesTheSame) {
  const Tiny t = refined_tiny(5, 0.01);
  const RunOut whole = run_all(t);
  ASSERT_TRUE(whole.refinement.done);
  // Stop after every possible stage, resume, and compare.
  for (std::size_t stop = 1; stop < whole.stages.size(); ++stop) {
    std::stringstream checkpoint;
    {
      CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
      for (std::size_t k = 0; k < stop; ++k) proto.run_stage();
      proto.save(checkpoint);
    }
    CompressionProtocol<2> resumed(t.sim, t.packing, t.protocol);
    resumed.load(checkpoint);
    while (!resumed.done()) resumed.run_stage();
    const Refinement& f = resumed.refinement();
    ASSERT_EQ(f.sub_stages.size(), whole.refinement.sub_stages.size()) << "stopped after " << stop;
    EXPECT_EQ(f.lo_stage, whole.refinement.lo_stage);
    EXPECT_EQ(f.rho_j(), whole.refinement.rho_j()) << "stopped after " << stop;
    for (std::size_t j = 0; j < f.sub_stages.size(); ++j)
      EXPECT_EQ(f.sub_stages[j].kinetic_energy, whole.refinement.sub_stages[j].kinetic_energy);
  }
  // A finished run's checkpoint carries the refinement.
  CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
  while (!proto.done()) proto.run_stage();
  std::stringstream checkpoint;
  proto.save(checkpoint);
  CompressionProtocol<2> loaded(t.sim, t.packing, t.protocol);
  loaded.load(checkpoint);
  EXPECT_TRUE(loaded.done());
  // Everything but the measured seconds, which the checkpoint does not keep
  // (its bytes depend on the input and seed alone: two runs write the same).
  Refinement expected = proto.refinement();
  for (auto& x : expected.sub_stages) x.wall_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refinement_csv(loaded.refinement()), refinement_csv(expected));
  CompressionProtocol<2> again(t.sim, t.packing, t.protocol);
  while (!again.done()) again.run_stage();
  std::stringstream second;
  again.save(second);
  EXPECT_EQ(second.str(), checkpoint.str());
}

TEST(DemRefinement, CheckpointWithoutItSaysSo) {
  std::stringstream checkpoint;
  {
    const Tiny off = refined_tiny(5, 0);
    CompressionProtocol<2> proto(off.sim, off.packing, off.protocol);
    proto.run_stage();
    proto.run_stage();
    proto.save(checkpoint);
  }
  const Tiny on = refined_tiny(5, 0.01);
  CompressionProtocol<2> resumed(on.sim, on.packing, on.protocol);
  resumed.load(checkpoint);
  while (!resumed.done()) resumed.run_stage();
  EXPECT_FALSE(resumed.refinement().bracketed);
  EXPECT_TRUE(resumed.refinement().sub_stages.empty());
  EXPECT_NE(resumed.refinement().note.find("without the refinement"), std::string::npos);
  // The other way: a checkpoint with the block loads with refinement off.
  std::stringstream with;
  {
    CompressionProtocol<2> proto(on.sim, on.packing, on.protocol);
    proto.run_stage();
    proto.save(with);
  }
  const Tiny off = refined_tiny(5, 0);
  CompressionProtocol<2> plain(off.sim, off.packing, off.protocol);
  EXPECT_NO_THROW(plain.load(with));
  EXPECT_EQ(plain.stage(), 1u);
  // Garbage after the simulation state is refused when refinement is on.
  std::stringstream bad;
  {
    CompressionProtocol<2> proto(off.sim, off.packing, off.protocol);
    proto.run_stage();
    proto.save(bad);
    bad << "garbage!";
  }
  CompressionProtocol<2> strict(on.sim, on.packing, on.protocol);
  EXPECT_THROW(strict.load(bad), forcenet::InputError);
}

TEST(DemRefinement, StepOutsideTheStageRefused) {
  for (Real step : {-0.001, 0.04, 0.05, std::numeric_limits<Real>::quiet_NaN()}) {
    const Tiny t = refined_tiny(5, step);
    EXPECT_THROW(CompressionProtocol<2>(t.sim, t.packing, t.protocol), forcenet::InputError) << step;
  }
}

// A run the DEM stopped in a stage (refine_stopped from the checkpoint of its
// last completed stage, compress-demo --refine-only) measures the same bits
// as a run that ended there by rho_max, one stage spacing past the bracket.
TEST(DemRefinement, StoppedRunRefinedFromItsCheckpointRefinesTheSame) {
  const RunOut whole = run_all(refined_tiny(5, 0.01));
  const Refinement& f = whole.refinement;
  ASSERT_TRUE(f.done);
  Tiny cut = refined_tiny(5, 0.01);
  cut.protocol.rho_max = f.hi_target + 0.04;
  const RunOut ended = run_all(cut);
  // The whole run's stages up to that target, then a stop (as the DEM's
  // would leave it: the checkpoint of the last completed stage), refined.
  const Tiny t = refined_tiny(5, 0.01);
  std::stringstream checkpoint;
  {
    CompressionProtocol<2> proto(t.sim, t.packing, t.protocol);
    for (std::size_t k = 0; k < ended.stages.size(); ++k) proto.run_stage();
    ASSERT_FALSE(proto.done());
    EXPECT_FALSE(proto.refinement().done);
    proto.save(checkpoint);
  }
  CompressionProtocol<2> stopped(t.sim, t.packing, t.protocol);
  stopped.load(checkpoint);
  const std::size_t stage = stopped.stage();
  stopped.refine_stopped();
  const Refinement& g = stopped.refinement();
  ASSERT_TRUE(g.done) << g.note;
  EXPECT_EQ(stopped.stage(), stage);  // no stage run
  EXPECT_FALSE(stopped.done());
  Refinement a = ended.refinement, b = g;
  for (auto* r : {&a, &b})
    for (auto& x : r->sub_stages) x.wall_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refinement_csv(b), refinement_csv(a));
  // Its checkpoint now says refined, and a second call does nothing.
  std::stringstream again;
  stopped.save(again);
  CompressionProtocol<2> loaded(t.sim, t.packing, t.protocol);
  loaded.load(again);
  EXPECT_TRUE(loaded.refinement().done);
  const std::size_t rows = loaded.refinement().sub_stages.size();
  loaded.refine_stopped();
  EXPECT_EQ(loaded.refinement().sub_stages.size(), rows);
}

TEST(DemRefinement, RunEndingOneStageAfterTheBracketRefinesTheSame) {
  // The bracket is the steepest pair over the stages run, and the steps stop
  // one stage spacing past it: a run ending there (rho_max = upper target +
  // delta_rho) measures the same bits as the whole run (docs/data: the refined
  // ensembles ran so).
  const RunOut whole = run_all(refined_tiny(5, 0.01));
  const Refinement& f = whole.refinement;
  ASSERT_TRUE(f.done);
  ASSERT_LT(f.hi_target + 0.04, 0.84 - 1e-9) << "the test needs a bracket that leaves stages after it";
  Tiny cut = refined_tiny(5, 0.01);
  cut.protocol.rho_max = f.hi_target + 0.04;
  const RunOut part = run_all(cut);
  EXPECT_LT(part.stages.size(), whole.stages.size());
  const Refinement& g = part.refinement;
  EXPECT_EQ(g.lo_stage, f.lo_stage);
  EXPECT_EQ(g.rho_j(), f.rho_j());
  EXPECT_EQ(g.fine_jammed, f.fine_jammed);
  EXPECT_EQ(g.fine_lo, f.fine_lo);
  EXPECT_EQ(g.fine_hi, f.fine_hi);
  ASSERT_EQ(g.sub_stages.size(), f.sub_stages.size());
  for (std::size_t j = 0; j < f.sub_stages.size(); ++j) {
    EXPECT_EQ(g.sub_stages[j].rho, f.sub_stages[j].rho);
    EXPECT_EQ(g.sub_stages[j].kinetic_energy, f.sub_stages[j].kinetic_energy);
    EXPECT_EQ(g.sub_stages[j].contacts, f.sub_stages[j].contacts);
  }
}
