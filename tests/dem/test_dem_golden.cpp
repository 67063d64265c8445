// Bit-for-bit reproduction of trajectories recorded before the DEM's input
// validation existed (tests/data/dem-golden/README.md): the checks may only
// refuse inputs, never change a run that passes them. Each case builds the
// protocol exactly as compress-demo does and writes the last snapshot with the
// same provenance line.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/io/contact_file.hpp"

using namespace forcenet::dem;

namespace {

struct GoldenCase {
  const char* stem;
  const char* preset;
  std::uint64_t seed;
  const char* integrator;  // "" : the preset's
  double dt;               // 0 : the preset's
  double mu;
  double rho_max;
  std::uint64_t relax_window;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <int D>
void check(const GoldenCase& c) {
  Preset p = make_preset(c.preset, "small", c.seed);
  if (*c.integrator) p.integrator = parse_integrator(c.integrator);
  if (c.dt != 0) p.dt = c.dt;
  p.protocol.relax_window = c.relax_window;
  p.protocol.rho_max = c.rho_max;
  p.model.restitution = 0.5;
  p.model.mu = c.mu;
  const Units units = make_units(MaterialParameters{}, p.law);
  SimulationOptions so;
  so.model = make_contact_model(p.model, units);
  so.integrator = p.integrator;
  so.dt = p.dt;
  const Packing packing = make_grid_packing(p.packing);
  CompressionProtocol<D> proto(so, packing, p.protocol);
  StageResult r;
  while (!proto.done()) r = proto.run_stage();
  char provenance[256];
  std::snprintf(provenance, sizeof provenance, "compress-demo %s %s seed %llu stage %zu rho %.6f step %llu",
                p.name.c_str(), p.size.c_str(), static_cast<unsigned long long>(c.seed), r.stage, r.rho,
                static_cast<unsigned long long>(r.total_steps));
  std::ostringstream contacts, positions;
  forcenet::io::write_contacts(contacts, r.network, provenance);
  forcenet::io::write_positions(positions, r.network, provenance);
  const std::string base = std::string(FORCENET_TEST_DATA_DIR) + "/dem-golden/" + c.stem;
  const std::string want_contacts = read_file(base + ".contacts"), want_positions = read_file(base + ".positions");
  ASSERT_FALSE(want_contacts.empty()) << base << ".contacts is missing";
  // Compare the first lines separately: they say which stage and step differ.
  EXPECT_EQ(contacts.str().substr(0, contacts.str().find('\n')), want_contacts.substr(0, want_contacts.find('\n')));
  EXPECT_TRUE(contacts.str() == want_contacts) << c.stem << ".contacts differs";
  EXPECT_TRUE(positions.str() == want_positions) << c.stem << ".positions differs";
}

}  // namespace

TEST(DemGolden, HertzVerlet2D) { check<2>({"2d-hertz-verlet", "2d-hertz", 3, "", 0, 0.5, 0.84, 2000}); }
TEST(DemGolden, HertzGearFrictionless2D) { check<2>({"2d-hertz-gear-mu0", "2d-hertz", 9, "gear", 0, 0.0, 0.80, 1000}); }
TEST(DemGolden, LinearLargeStep2D) { check<2>({"2d-linear-dt0.15", "2d-linear", 7, "", 0.15, 0.5, 0.80, 1000}); }
TEST(DemGolden, Hertz3D) { check<3>({"3d-hertz", "3d-hertz", 5, "", 0, 0.5, 0.54, 1000}); }
