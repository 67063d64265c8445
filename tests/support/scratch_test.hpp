// A test fixture with a scratch directory of its own: made empty before the
// test (named after the test and the process), removed after it, and files
// written into it. For tests that write inputs and run a reader or a program
// on them.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "run_command.hpp"

namespace forcenet::testing {

class ScratchTest : public ::testing::Test {
protected:
  ScratchTest() : dir(scratch_dir(current_test_name())) {}
  ~ScratchTest() override {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }

  // Writes `text` to dir/name (making its folders), byte for byte; returns the path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = dir / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  const std::filesystem::path dir;

private:
  static std::string current_test_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return info ? std::string(info->test_suite_name()) + "-" + info->name() : std::string("scratch");
  }
};

}  // namespace forcenet::testing
