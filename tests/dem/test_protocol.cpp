// The compression protocol: snapshots, determinism, checkpoint and resume.
#include <gtest/gtest.h>

#include <sstream>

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
