// forcenet::frontend: the threshold grammar and its rules, the named options,
// the table schemas and the DEM stage row.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/frontend/options.hpp"
#include "forcenet/frontend/tables.hpp"
#include "forcenet/frontend/thresholds.hpp"
#ifdef FORCENET_FRONTEND_WITH_DEM
#include "forcenet/frontend/stage_writer.hpp"
#endif

namespace fe = forcenet::frontend;
namespace ft = forcenet::topology;

namespace {

std::string error_of(const std::string& spec, const fe::ThresholdRules& rules = {}) {
  try {
    fe::parse_thresholds(spec, "-t", rules);
  } catch (const forcenet::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(FrontendThresholds, GridAndList) {
  EXPECT_EQ(fe::parse_thresholds("0:1:0.25", "-t"), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  // The grid's values are the printed ones (0.15, not 0.15000000000000002).
  EXPECT_EQ(fe::parse_thresholds("0:0.2:0.05", "-t"), (std::vector<double>{0, 0.05, 0.1, 0.15, 0.2}));
  EXPECT_EQ(fe::parse_thresholds("2,0.5,1e-3", "-t"), (std::vector<double>{2, 0.5, 0.001}));
  EXPECT_EQ(fe::parse_thresholds("1,1", "-t"), (std::vector<double>{1, 1}));
  EXPECT_EQ(fe::parse_thresholds("0.5", "t"), std::vector<double>{0.5});
}

TEST(FrontendThresholds, OneTextPerProblem) {
  const std::string what = " is not a number (LO:HI:STEP or T1,T2,...)";
  EXPECT_EQ(error_of(""), "-t: ''" + what);
  EXPECT_EQ(error_of("0,x"), "-t: 'x'" + what);
  EXPECT_EQ(error_of("1,,2"), "-t: ''" + what);
  EXPECT_EQ(error_of(" 1"), "-t: ' 1'" + what);
  EXPECT_EQ(error_of("+1"), "-t: '+1'" + what);
  EXPECT_EQ(error_of("0x10"), "-t: '0x10'" + what);
  EXPECT_EQ(error_of("1e400"), "-t: '1e400'" + what);
  EXPECT_EQ(error_of("0:x:1"), "-t: 'x'" + what);
  EXPECT_EQ(error_of("0:1"), "-t: a grid is LO:HI:STEP, got '0:1'");
  EXPECT_EQ(error_of("0:1:2:3"), "-t: a grid is LO:HI:STEP, got '0:1:2:3'");
  EXPECT_EQ(error_of("1:0:0.1"), "-t 1:0:0.1: threshold grid stop is below its start");
  EXPECT_EQ(error_of("0:1:0"), "-t 0:1:0: threshold grid step must be positive");
  EXPECT_EQ(error_of("0:inf:1"), "-t 0:inf:1: threshold grid start, stop and step must be finite");
  EXPECT_EQ(error_of("-1"), "-t: thresholds must be non-negative, got -1");
  EXPECT_EQ(error_of("0,-0.5"), "-t: thresholds must be non-negative, got -0.5");
  EXPECT_EQ(error_of("nan"), "-t: thresholds must be non-negative, got nan");
  EXPECT_EQ(error_of("inf"), "-t: thresholds must be finite, got inf");
}

TEST(FrontendThresholds, EnsembleRules) {
  const auto rules = fe::ensemble_threshold_rules();
  EXPECT_EQ(fe::parse_thresholds("0.5,1,2", "-t", rules), (std::vector<double>{0.5, 1, 2}));
  EXPECT_EQ(error_of("1,0.5", rules), "-t: thresholds must increase, got 0.5 after 1");
  EXPECT_EQ(error_of("1,1", rules), "-t: thresholds must increase, got 1 after 1");
  EXPECT_EQ(fe::parse_thresholds("0:9999:1", "-t", rules).size(), 10000u);
  EXPECT_EQ(error_of("0:10000:1", rules), "-t: more than 10000 thresholds");
  // Without the rules the same specs are fine.
  EXPECT_EQ(error_of("1,0.5"), "(accepted)");
  EXPECT_EQ(error_of("0:10000:1"), "(accepted)");
  // Numbers given as numbers follow the same rules.
  EXPECT_THROW(fe::check_thresholds({0.5, -1}, "thresholds"), forcenet::InputError);
  EXPECT_NO_THROW(fe::check_thresholds({}, "thresholds"));
}

TEST(FrontendOptions, NamesAndDefaults) {
  EXPECT_EQ(fe::option_name("three_cycles", fe::Naming::Cli), "--three-cycles");
  EXPECT_EQ(fe::option_name("three_cycles", fe::Naming::Python), "three_cycles");
  const auto f = fe::filtration_options(fe::FiltrationChoice{}, fe::Naming::Python);
  const ft::FiltrationOptions library;
  EXPECT_EQ(f.normalize, library.normalize);
  EXPECT_EQ(f.rattlers, library.rattlers);
  EXPECT_EQ(f.three_cycles, library.three_cycles);
  EXPECT_EQ(f.max_hom, -1);
  EXPECT_EQ(f.memory_budget, std::size_t{8} << 30);
  fe::FiltrationChoice c;
  c.normalize = "raw";
  try {
    fe::filtration_options(c, fe::Naming::Cli);
    FAIL() << "accepted normalize raw";
  } catch (const forcenet::InputError& e) {
    EXPECT_STREQ(e.what(), "--normalize: 'raw' is not one of mean, none");
  }
  c = {};
  c.max_hom = 4;
  EXPECT_THROW(fe::filtration_options(c, fe::Naming::Python), forcenet::InputError);
  c = {};
  c.dim = 1;
  try {
    fe::filtration_options(c, fe::Naming::Python);
    FAIL() << "accepted dim 1";
  } catch (const forcenet::InputError& e) {
    EXPECT_STREQ(e.what(), "dim must be 2 or 3, got 1");
  }
}

TEST(FrontendOptions, SourceWalls) {
  fe::SourceChoice c;
  c.fstat_walls.push_back(fe::split_assignment("y-=-1", "--fstat-wall"));
  c.lammps_walls.push_back({"x+", "f_right"});
  const auto s = fe::source_options(c, fe::Naming::Cli);
  ASSERT_EQ(s.fstat.walls.size(), 1u);
  EXPECT_EQ(s.fstat.walls[0].first, -1);
  ASSERT_EQ(s.lammps.atoms.walls.size(), 1u);
  EXPECT_EQ(s.lammps.atoms.walls[0].fix, "f_right");
  EXPECT_THROW(fe::split_assignment("y-", "--fstat-wall"), forcenet::InputError);
  c.lammps_walls = {{"up", "f"}};
  try {
    fe::source_options(c, fe::Naming::Python);
    FAIL() << "accepted wall 'up'";
  } catch (const forcenet::InputError& e) {
    EXPECT_STREQ(e.what(), "lammps_wall: unknown wall name 'up' (walls are x- x+ y- y+ z- z+)");
  }
}

TEST(FrontendTables, StatsAndPdfSchemas) {
  std::vector<std::string> names;
  for (const auto& c : fe::stats_columns()) names.push_back(c.name);
  EXPECT_EQ(names.size(), 18u);
  EXPECT_EQ(names.front(), "threshold");
  EXPECT_EQ(names.back(), "phi_c");
  // An empty histogram: counts 0, density undefined (an empty field).
  ft::Histogram h;
  h.edges = {0, 0.5, 1};
  h.counts = {0, 0};
  h.density = {0, 0};
  std::ostringstream out;
  fe::write_csv(out, fe::pdf_columns(), fe::pdf_rows(h));
  EXPECT_EQ(out.str(), "bin_lo,bin_hi,count,density\n0,0.5,0,\n0.5,1,0,\n");
}

#ifdef FORCENET_FRONTEND_WITH_DEM
TEST(FrontendStageWriter, HeaderAndRow) {
  const std::string header = fe::StageWriter::header();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 20);
  forcenet::dem::StageResult r;
  r.stage = 3;
  r.target_rho = 0.56;
  r.rho = 0.56000012;
  fe::StageTopology topo;  // not computed: B and TP empty
  const auto empty = fe::StageWriter::row(r, topo, 2);
  EXPECT_EQ(std::count(empty.begin(), empty.end(), ','), 20);
  EXPECT_TRUE(empty.ends_with(",,,,,,\n")) << empty;
  topo.ok = true;
  topo.betti = {4, 2, 0};
  topo.tp = {1.5, 0.25, 0};
  const auto row = fe::StageWriter::row(r, topo, 2);
  EXPECT_EQ(row.substr(0, 21), "3,0.560000,0.56000012");
  EXPECT_TRUE(row.ends_with(",4,2,,1.5,0.25,\n")) << row;
  EXPECT_EQ(fe::stage_name(7), "stage-007");
}
#endif
