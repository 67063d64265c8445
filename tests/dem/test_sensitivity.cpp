// The sensitivity knobs of compress-demo (RunOptions): each one changes the
// trajectory and is named in run.txt; the defaults are the presets' own
// choices, so a run.txt written before the knobs existed still matches.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/run_setup.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"

using namespace forcenet::dem;

namespace {

// The tiny system of test_protocol.cpp (60 disks, 25x the paper's wall speed,
// short windows), built from run options as compress-demo builds its runs.
std::string final_state(const RunOptions& o) {
  RunSetup s = make_run_setup(o, 3);
  s.preset.packing.count = 60;
  s.preset.packing.box_side = 0;
  s.preset.protocol.wall_speed *= 25;
  s.preset.protocol.relax_window = o.relax_window ? o.relax_window : 2000;
  s.preset.protocol.delta_rho = 0.06;
  s.preset.protocol.rho_max = 0.80;
  CompressionProtocol<2> proto(s.sim, make_packing(s.preset.packing), s.preset.protocol);
  StageResult r;
  while (!proto.done()) r = proto.run_stage();
  std::ostringstream text;
  forcenet::io::write_contacts(text, r.network);
  forcenet::io::write_positions(text, r.network);
  return text.str();
}

struct Knob {
  const char* name;
  std::function<void(RunOptions&)> set;
  const char* line;  // what run.txt must then say
  // Applied to the reference run too (a knob that needs a smaller dt is
  // compared with the preset at that dt, so the knob alone makes the change).
  std::function<void(RunOptions&)> base = [](RunOptions&) {};
};

void PrintTo(const Knob& k, std::ostream* os) { *os << k.name; }

RunOptions defaults() {
  RunOptions o;
  o.relax_window = 2000;
  return o;
}

class SensitivityKnob : public ::testing::TestWithParam<Knob> {};

TEST_P(SensitivityKnob, ChangesTheRunAndIsRecorded) {
  const Knob& k = GetParam();
  RunOptions ref = defaults();
  k.base(ref);
  RunOptions o = ref;
  k.set(o);
  const RunSetup s = make_run_setup(o, 3);
  const std::string print = run_fingerprint(s.preset, s.sim);
  std::string line = k.line;
  if (line == "wall_speed = ") {  // the factor times the preset's v0, to the bit
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g",
                  o.wall_speed_factor * make_run_setup(defaults(), 3).preset.protocol.wall_speed);
    line += buf;
  }
  EXPECT_NE(print.find("\n" + line + "\n"), std::string::npos) << print;
  EXPECT_NE(print, [] {
    const RunSetup d = make_run_setup(defaults(), 3);
    return run_fingerprint(d.preset, d.sim);
  }());
  // References shared by the knobs with the same base (most use the preset's).
  static std::map<std::string, std::string> references;
  const RunSetup rs = make_run_setup(ref, 3);
  const std::string key = run_fingerprint(rs.preset, rs.sim);
  if (!references.count(key)) references[key] = final_state(ref);
  EXPECT_NE(final_state(o), references[key]) << k.name << " did not change the trajectory";
}

INSTANTIATE_TEST_SUITE_P(
    Knobs, SensitivityKnob,
    ::testing::Values(
        Knob{"damping_limit_005", [](RunOptions& o) { o.damping_limit = 0.05; }, "damping_limit = 0.050000000000000003"},
        Knob{"damping_limit_off", [](RunOptions& o) { o.damping_limit = 0; }, "damping_limit = 0",
             [](RunOptions& o) { o.dt = 0.003; }},
        Knob{"literal_rule", [](RunOptions& o) { o.rule = "literal"; }, "rule = literal"},
        Knob{"restitution_08", [](RunOptions& o) { o.restitution = 0.8; }, "restitution = 0.80000000000000004"},
        Knob{"mu_0", [](RunOptions& o) { o.mu = 0; }, "mu = 0"},
        Knob{"no_tangential_damping", [](RunOptions& o) { o.tangential_damping = 0; }, "gamma_t = 0"},
        Knob{"no_wall_friction", [](RunOptions& o) { o.wall_friction = false; }, "wall_friction = off"},
        Knob{"relax_window", [](RunOptions& o) { o.relax_window = 4000; }, "relax_window = 4000"},
        Knob{"wall_speed_x2", [](RunOptions& o) { o.wall_speed_factor = 2; }, "wall_speed = "},
        Knob{"gear", [](RunOptions& o) { o.integrator = "gear"; }, "integrator = gear",
             [](RunOptions& o) { o.dt = 0.005; }},
        Knob{"random_start", [](RunOptions& o) { o.start = "random"; }, "start = random"},
        Knob{"spring_not_rescaled", [](RunOptions& o) { o.spring_at_cap = "none"; }, "spring_at_cap = none"},
        Knob{"spring_lammps", [](RunOptions& o) { o.spring_at_cap = "lammps"; }, "spring_at_cap = lammps"},
        Knob{"translational_slip", [](RunOptions& o) { o.slip_velocity = "translational"; },
             "slip_velocity = translational"},
        Knob{"plexiglass_walls", [](RunOptions& o) { o.wall_material = "plexiglass"; }, "wall_model = own"},
        Knob{"wall_speed_x01", [](RunOptions& o) { o.wall_speed_factor = 0.1; }, "wall_speed = "}),
    [](const ::testing::TestParamInfo<Knob>& i) { return std::string(i.param.name); });

TEST(SensitivityKnobs, DefaultsAreThePresetsAndMatchOldRunFiles) {
  const RunSetup d = make_run_setup(RunOptions{}, 5);
  // Explicit defaults give the same setup as none.
  RunOptions o;
  o.rule = "attractive";
  o.tangential_damping = 1;
  o.wall_speed_factor = 1;
  o.start = "grid";
  o.spring_at_cap = "rescale";
  o.slip_velocity = "full";
  o.wall_material = "particle";
  const RunSetup e = make_run_setup(o, 5);
  EXPECT_FALSE(e.sim.wall_model.has_value());
  const std::string print = run_fingerprint(d.preset, d.sim);
  EXPECT_EQ(run_fingerprint(e.preset, e.sim), print);
  EXPECT_NE(print.find("\nrestitution = 0.5\nwall_friction = on\nstart = grid\n"), std::string::npos) << print;
  // A run.txt from before the knobs: the same text without their three lines.
  const std::string old = print.substr(0, print.find("restitution = "));
  EXPECT_TRUE(fingerprint_matches(old, d.preset, d.sim));
  EXPECT_TRUE(fingerprint_matches(print, d.preset, d.sim));
  // ... but not for a run with a knob that old binaries did not have.
  RunOptions r;
  r.start = "random";
  const RunSetup rs = make_run_setup(r, 5);
  EXPECT_FALSE(fingerprint_matches(old, rs.preset, rs.sim));
  r = RunOptions{};
  r.wall_friction = false;
  const RunSetup ws = make_run_setup(r, 5);
  EXPECT_FALSE(fingerprint_matches(old, ws.preset, ws.sim));
  EXPECT_FALSE(fingerprint_matches(old + "x", d.preset, d.sim));
}

TEST(SensitivityKnobs, InvalidValuesAreRefused) {
  const auto refused = [](const std::function<void(RunOptions&)>& set, const char* word) {
    RunOptions o;
    set(o);
    try {
      make_run_setup(o, 1);
      ADD_FAILURE() << "accepted; expected an error naming " << word;
    } catch (const forcenet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  refused([](RunOptions& o) { o.rule = "none"; }, "zero-force rule");
  refused([](RunOptions& o) { o.rule = "sticky"; }, "zero-force rule");
  refused([](RunOptions& o) { o.tangential_damping = NAN; }, "tangential damping");
  refused([](RunOptions& o) { o.wall_speed_factor = 0; }, "wall speed factor");
  refused([](RunOptions& o) { o.wall_speed_factor = -2; }, "wall speed factor");
  refused([](RunOptions& o) { o.wall_speed_factor = INFINITY; }, "wall speed factor");
  refused([](RunOptions& o) { o.start = "hexagonal"; }, "start");
}

TEST(SensitivityKnobs, RandomStartKeepsSizesAndBoxAndOverlapsNothing) {
  for (const char* preset : {"2d-hertz", "3d-hertz"}) {
    PackingSpec spec = make_preset(preset, "small", 7).packing;
    const Packing grid = make_packing(spec);
    spec.start = StartKind::RandomSequential;
    const Packing rsa = make_packing(spec);
    ASSERT_EQ(rsa.size(), grid.size());
    EXPECT_EQ(rsa.radius, grid.radius);
    EXPECT_EQ(rsa.velocity, grid.velocity);
    EXPECT_EQ(rsa.hi, grid.hi);
    EXPECT_NE(rsa.position, grid.position);
    for (std::size_t i = 0; i < rsa.size(); ++i) {
      for (int a = 0; a < rsa.dim; ++a) {
        EXPECT_GE(rsa.position[i][a] - rsa.radius[i], rsa.lo[a]);
        EXPECT_LE(rsa.position[i][a] + rsa.radius[i], rsa.hi[a]);
      }
      for (std::size_t j = i + 1; j < rsa.size(); ++j) {
        Real d2 = 0;
        for (int a = 0; a < rsa.dim; ++a) d2 += std::pow(rsa.position[i][a] - rsa.position[j][a], 2);
        EXPECT_GE(std::sqrt(d2), rsa.radius[i] + rsa.radius[j]) << preset << " " << i << " " << j;
      }
    }
    // Seeded: the same spec places the same way.
    EXPECT_EQ(make_packing(spec).position, rsa.position);
  }
  EXPECT_EQ(parse_start("grid"), StartKind::Grid);
  EXPECT_THROW(parse_start("lattice"), forcenet::InputError);
  // A box too full for random addition: refused, not an endless loop.
  PackingSpec full = make_preset("2d-hertz", "small", 1).packing;
  full.box_side = 0;  // equal disks on a grid that alone sets the box: rho0 = 0.77, above random addition's 0.547
  full.size_ratio = 1;
  full.count = 100;
  full.start = StartKind::RandomSequential;
  EXPECT_THROW(make_packing(full), forcenet::InputError);
}

}  // namespace
