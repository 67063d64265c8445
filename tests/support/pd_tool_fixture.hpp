// The fixture every pd-tool end-to-end test shares: a scratch directory per
// test, files written into it, the binary run through the shell with its exit
// code and both streams captured. PD_TOOL is the binary's path (set by CMake).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include "run_command.hpp"

namespace forcenet::testing {

inline const std::string& pd_tool_path() {
  static const std::string path = PD_TOOL;
  return path;
}

// The cells of a CSV text, row by row (no quoting: pd-tool's CSV quotes only
// labels with commas, which these tests do not use).
inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

class PdToolTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = scratch_dir(std::string(info->test_suite_name()) + "-" + info->name());
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // Writes `text` to dir_/name (making its folders) and returns the path.
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // The same, shell-quoted, ready for a command line.
  std::string write_arg(const std::string& name, const std::string& text) { return shell_quote(write(name, text)); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // pd-tool ARGS (ARGS as the shell reads them; standard input is empty).
  CommandResult tool(const std::string& args) const { return run_command(shell_quote(pd_tool_path()) + " " + args); }

  // A refusal: the exit code, no output, and one stderr line holding `fragment`.
  static void expect_one_line_error(const CommandResult& r, const std::string& fragment, int code = 2) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  }

  std::filesystem::path dir_;
};

}  // namespace forcenet::testing
