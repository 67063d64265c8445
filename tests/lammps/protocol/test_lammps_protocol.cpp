// The LAMMPS run of the paper's protocol (apps/report/lammps-protocol/): 50
// disks of the 2d-hertz preset through run.sh with the real `lmp`, from the
// dilute start past jamming. Checked against forcenet's own
// CompressionProtocol on the same start: the stages, their compression steps
// and packing fractions must be the same, the network forcenet reads from each
// LAMMPS dump must hold every touching pair of its atom dump, and both codes must jam
// (Z jumping to a frictional jammed value) near the same rho. Then the report's
// reader (compare_protocol) on the two runs, and bad input to the tool.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/io/csv_table.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "lammps_protocol.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
namespace dem = forcenet::dem;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

constexpr int kCount = 50;
constexpr double kBox = 8, kRhoMax = 0.86;
constexpr std::uint64_t kWindow = 2000, kSeed = 1;

std::string tool() { return LAMMPS_PROTOCOL_TOOL; }

// The LAMMPS run, once for all tests of this file.
const fs::path& lammps_run() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir("lammps_protocol_run") / "seed-01";
    const std::string cmd = "LMP=" + shell_quote(FORCENET_LMP) + " LAMMPS_PROTOCOL_TOOL=" + shell_quote(tool()) + " " +
                            shell_quote(LAMMPS_PROTOCOL_RUN) + " unused " + shell_quote(d.string()) + " " +
                            std::to_string(kSeed) + " --count " + std::to_string(kCount) + " --box-side 8" +
                            " --relax-window " + std::to_string(kWindow) + " --rho-max 0.86";
    const auto r = run_command(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.out << r.err;
    return d;
  }();
  return dir;
}

struct ForcenetStage {
  double rho = 0, z = 0;
  std::uint64_t compression = 0;
};

// forcenet's own protocol on the same preset, seed and changes.
const std::vector<ForcenetStage>& forcenet_run() {
  static const std::vector<ForcenetStage> stages = [] {
    dem::Preset p = dem::make_preset("2d-hertz", "small", kSeed);
    p.packing.count = kCount;
    p.packing.box_side = kBox;
    p.protocol.relax_window = kWindow;
    p.protocol.rho_max = kRhoMax;
    dem::SimulationOptions so;
    so.model = dem::make_contact_model(p.model, dem::make_units(dem::MaterialParameters{}, p.law));
    so.dt = p.dt;
    so.integrator = p.integrator;
    dem::CompressionProtocol<2> proto(so, dem::make_packing(p.packing), p.protocol);
    std::vector<ForcenetStage> out;
    while (!proto.done()) {
      const auto r = proto.run_stage();
      out.push_back({r.rho, r.mean_contact_number, r.compression_steps});
    }
    return out;
  }();
  return stages;
}

TEST(LammpsProtocol, SameStagesAsForcenetAndEveryDumpIsRead) {
  const auto& dir = lammps_run();
  ASSERT_TRUE(fs::exists(dir / "stages.csv")) << read_text(dir / "lammps.log");
  const forcenet::io::CsvTable t = forcenet::io::read_csv_table(dir / "stages.csv");
  const auto& f = forcenet_run();
  ASSERT_EQ(t.row_count(), f.size());
  ASSERT_GE(f.size(), 20u);  // 0.42 .. 0.86
  auto at = [&](std::size_t r, const char* c) { return std::stod(t.text(r, c)); };
  for (std::size_t k = 0; k < f.size(); ++k) {
    SCOPED_TRACE("stage " + std::to_string(k));
    // The walls travel the same steps per stage as forcenet's.
    EXPECT_EQ(static_cast<std::uint64_t>(at(k, "compression_steps")), f[k].compression);
    EXPECT_NEAR(at(k, "rho"), f[k].rho, 1e-6);
    EXPECT_NEAR(at(k, "rho"), at(k, "target_rho"), 1e-5);
    // measure refuses a dump whose contacts are not the atom dump's touching
    // pairs; LAMMPS' compute contact/atom agrees in this gentle run.
    EXPECT_EQ(at(k, "contacts"), at(k, "lammps_contacts"));
    EXPECT_EQ(at(k, "relaxed"), 1);
    EXPECT_GE(at(k, "Z"), 0);
    EXPECT_LE(at(k, "Z"), 6);
  }
  // Dilute at the start, jammed at the end: frictional disks jam at Z ~ 3.
  EXPECT_LT(at(0, "Z"), 0.5);
  const std::size_t last = f.size() - 1;
  EXPECT_GT(at(last, "Z"), 2.5);
  EXPECT_LT(at(last, "Z"), 4.5);
  EXPECT_EQ(at(last, "percolating"), 1);
  EXPECT_GT(f[last].z, 2.5);
  // The atom dump gives the packing fraction from the wall contacts (x - r
  // at a wall): a little below the walls' own once the walls are touched.
  EXPECT_NEAR(at(last, "rho_reader"), at(last, "rho"), 0.06);
  EXPECT_GT(at(last, "wall_contacts"), 0);
  EXPECT_NE(read_text(dir / "setup.txt").find("lammps_version = "), std::string::npos);
}

TEST(LammpsProtocol, ReportPairsTheSeedsAndFindsBothJumps) {
  const auto& dir = lammps_run();
  ASSERT_TRUE(fs::exists(dir / "stages.csv"));
  // The layout of docs/data: LAMMPS runs in D/lammps-protocol/small/seed-NN,
  // compress-demo's realization in an ensemble directory's run-NN.
  const fs::path root = scratch_dir("lammps_protocol_report");
  fs::create_directories(root / "lammps-protocol" / "small" / "seed-01");
  fs::copy_file(dir / "stages.csv", root / "lammps-protocol" / "small" / "seed-01" / "stages.csv");
  fs::copy_file(dir / "setup.txt", root / "lammps-protocol" / "small" / "seed-01" / "setup.txt");
  fs::create_directories(root / "ens" / "run-01");
  std::ofstream(root / "ens" / "ensemble.txt") << "base_seed = 1\npreset = 2d-hertz\nsize = small\n";
  {
    std::ofstream s(root / "ens" / "run-01" / "stages.csv");
    s.precision(17);
    s << "stage,rho,Z,compression_steps\n";
    const auto& f = forcenet_run();
    for (std::size_t k = 0; k < f.size(); ++k) s << k << ',' << f[k].rho << ',' << f[k].z << ',' << f[k].compression << '\n';
  }
  const auto c = forcenet::report::compare_protocol(root / "lammps-protocol", "small", root / "ens");
  ASSERT_EQ(c.pairs.size(), 1u);
  const auto& p = c.pairs[0];
  EXPECT_EQ(p.seed, 1);
  EXPECT_EQ(p.same_compression, p.stages);
  EXPECT_GT(p.rho_j_lammps, 0.70);
  EXPECT_LT(p.rho_j_lammps, 0.84);
  EXPECT_GT(p.rho_j_forcenet, 0.70);
  EXPECT_LT(p.rho_j_forcenet, 0.84);
  EXPECT_GE(p.rho_jammed_lammps, p.rho_j_lammps);
  EXPECT_GT(p.z_jammed_lammps, 1.5);
  EXPECT_EQ(c.setup.count("lammps_pair"), 1u);

  // The page's section is found beside a 2d-hertz ensemble of the options.
  forcenet::report::Options o;
  o.size_checks.push_back({"2d-hertz", root / "ens"});
  const std::string md = forcenet::report::lammps_protocol_section(o);
  EXPECT_NE(md.find("## A second DEM on the same protocol"), std::string::npos);
  EXPECT_NE(md.find("| 1 | "), std::string::npos);
  // No data beside it: no section.
  forcenet::report::Options none;
  none.size_checks.push_back({"2d-hertz", root / "lammps-protocol"});
  EXPECT_EQ(forcenet::report::lammps_protocol_section(none), "");
}

TEST(LammpsProtocol, BadInputIsRefusedWithFileAndLine) {
  const auto& dir = lammps_run();
  ASSERT_TRUE(fs::exists(dir / "stages.txt"));
  const fs::path bad = scratch_dir("lammps_protocol_bad");
  fs::copy(dir, bad, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::remove(bad / "stages.csv");
  {
    std::ofstream s(bad / "stages.txt", std::ios::app);
    s << "99 0.9 0.9 1 1 1 1 1 1 1\n";  // a short line
  }
  auto r = run_command(shell_quote(tool()) + " measure " + shell_quote(bad.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stages.txt:25: expected 12 numbers"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad / "stages.csv"));
  // A local dump that lost a contact the atom dump shows (the last entry
  // removed, the count adjusted): the reader's network is then incomplete.
  fs::copy_file(dir / "stages.txt", bad / "stages.txt", fs::copy_options::overwrite_existing);
  {
    std::istringstream in(read_text(dir / "dumps" / "stage.22.local"));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_GT(lines.size(), 10u);
    lines.pop_back();
    for (std::size_t k = 0; k + 1 < lines.size(); ++k)
      if (lines[k] == "ITEM: NUMBER OF ENTRIES") lines[k + 1] = std::to_string(std::stoul(lines[k + 1]) - 1);
    std::ofstream out(bad / "dumps" / "stage.22.local");
    for (const auto& l : lines) out << l << '\n';
  }
  r = run_command(shell_quote(tool()) + " measure " + shell_quote(bad.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stage.22.local"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("touching pairs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad / "stages.csv"));
  // 3D presets are not driven.
  r = run_command(shell_quote(tool()) + " setup --preset 3d-hertz -o " + shell_quote((bad / "x").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2D presets only"), std::string::npos) << r.err;
}

}  // namespace
