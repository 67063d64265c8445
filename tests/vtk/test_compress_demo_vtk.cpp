// compress-demo --vtk: every stage as a .vtp and the run as stages.pvd (time =
// rho), opened with VTK's own reader (python3-vtk9) through check_vtk.py, in
// 2D and 3D, and across --resume.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "check_vtk.hpp"
#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;
using forcenet::testing::run_command;
using forcenet::testing::check_vtk;
using forcenet::testing::shell_quote;

std::string demo(const std::string& args) {
  const auto r = run_command(shell_quote(COMPRESS_DEMO) + " " + args);
  return r.exit_code == 0 ? std::string() : "exit " + std::to_string(r.exit_code) + ": " + r.err;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class CompressDemoVtk : public ::testing::Test {
protected:
  void SetUp() override {
    // A fresh directory of its own (mkdtemp), so that two runs of the suite
    // at once (a build tree and a clean clone) never share one.
    std::string pattern = (fs::temp_directory_path() /
                           ("forcenet-demo-vtk-" +
                            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-XXXXXX"))
                              .string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr) << pattern;
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CompressDemoVtk, TwoDimensionalStagesCarryTheArraysAndThePvdFollowsResume) {
  const auto out = dir_ / "run";
  ASSERT_EQ(demo("--preset 2d-hertz --size small --no-topology --vtk --stop-after 3 --out-dir " +
                 shell_quote(out.string())),
            "");
  for (const char* s : {"stage-000.vtp", "stage-001.vtp", "stage-002.vtp", "stages.pvd"})
    EXPECT_TRUE(fs::exists(out / s)) << s;
  EXPECT_EQ(count(slurp(out / "stages.pvd"), "<DataSet"), 3u);
  // 500 disks and two end points for each of the 4 wall segments.
  EXPECT_EQ(check_vtk({(out / "stage-002.vtp").string(), "points=508", "point:radius", "point:Z", "point:kinetic_energy",
                   "point:kind", "cell:normal_force", "cell:tangential_force", "cell:force_over_mean", "field:rho",
                   "range:point:kinetic_energy=0,1"}),
            "");
  ASSERT_EQ(demo("--preset 2d-hertz --size small --no-topology --vtk --resume --stop-after 1 --out-dir " +
                 shell_quote(out.string())),
            "");
  const std::string pvd = slurp(out / "stages.pvd");
  EXPECT_EQ(count(pvd, "<DataSet"), 4u) << pvd;
  EXPECT_NE(pvd.find("file=\"stage-003.vtp\""), std::string::npos) << pvd;
  EXPECT_EQ(check_vtk({(out / "stages.pvd").string(), "point:radius", "cell:force_over_mean"}), "");
}

TEST_F(CompressDemoVtk, ThreeDimensionalStagesOpen) {
  const auto out = dir_ / "run";
  ASSERT_EQ(demo("--preset 3d-hertz --size small --no-topology --vtk --stop-after 2 --out-dir " +
                 shell_quote(out.string())),
            "");
  // 500 spheres and four corners for each of the 6 wall faces.
  EXPECT_EQ(check_vtk({(out / "stages.pvd").string(), "points=524", "point:radius", "point:Z", "point:kinetic_energy",
                   "cell:normal_force", "cell:force_over_mean"}),
            "");
}

TEST_F(CompressDemoVtk, WithoutTheOptionNoVtkIsWritten) {
  const auto out = dir_ / "run";
  ASSERT_EQ(demo("--preset 2d-hertz --size small --no-topology --stop-after 1 --out-dir " + shell_quote(out.string())),
            "");
  EXPECT_TRUE(fs::exists(out / "stage-000.contacts"));
  EXPECT_FALSE(fs::exists(out / "stage-000.vtp"));
  EXPECT_FALSE(fs::exists(out / "stages.pvd"));
}

}  // namespace
