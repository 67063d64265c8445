// Every input the fuzzers (fuzz/, docs/reliability.md) found to crash a
// reader is kept in fuzz/regressions/READER/ and must now be refused with a
// forcenet::Error (one line, naming the file), nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/diagram_json.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

template <class Read>
void expect_refused(const std::string& reader, Read read) {
  const fs::path dir = fs::path(FORCENET_SOURCE_DIR) / "fuzz" / "regressions" / reader;
  std::size_t count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++count;
    try {
      read(entry.path());
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find(entry.path().string()), std::string::npos) << what;
    }
  }
  EXPECT_GT(count, 0u) << "no regression inputs in " << dir;
}

TEST(FuzzRegressions, DiagramJson) {
  expect_refused("diagram_json", [](const fs::path& p) { io::read_diagram_json(p); });
}

TEST(FuzzRegressions, DiagramJsonNumberOutOfRange) {
  std::istringstream in(R"({"format":"forcenet-diagrams","version":1,"diagrams":[{"dim":0,"pairs":[[2e308,1]],"essential":[]}]})");
  try {
    io::read_diagram_json(in, "big.json");
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "big.json: invalid JSON: number overflow parsing '2e308'");
  }
}

}  // namespace
}  // namespace forcenet::testing
