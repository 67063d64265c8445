// The plain contact reader: what it accepts, and a one-line file:line error
// for every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"

namespace forcenet::io {
namespace {

topology::ContactNetwork parse(const std::string& text, topology::ContactNetwork base = topology::ContactNetwork{}) {
  std::istringstream in(text);
  return read_contacts(in, "net.contacts", std::move(base));
}

topology::ContactNetwork parse_positions(const std::string& text) {
  std::istringstream in(text);
  return read_positions(in, "net.positions");
}

// The message of the ParseError the text raises ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "error must be one line";
    return e.what();
  }
  return "";
}

TEST(ContactReader, ReadsContactsWallsCommentsAndCommas) {
  auto net = parse(
      "# a comment\n"
      "# dim 3\n"
      "\n"
      "100 7 1.5\n"
      "7, 42, 2.5e-1   # trailing comment\n"
      "42\t100\t3\t2.9\t0.7\n"
      "42 z+ 0.25\r\n");
  EXPECT_EQ(net.dim(), 3);
  ASSERT_EQ(net.particle_count(), 3u);
  EXPECT_EQ(net.ids()[0], 100);  // particles in order of first appearance
  EXPECT_EQ(net.ids()[1], 7);
  EXPECT_EQ(net.ids()[2], 42);
  ASSERT_EQ(net.contact_count(), 3u);
  EXPECT_DOUBLE_EQ(net.force(1), 0.25);
  EXPECT_TRUE(std::isnan(net.normal_force(0)));
  EXPECT_DOUBLE_EQ(net.normal_force(2), 2.9);
  EXPECT_DOUBLE_EQ(net.tangential_force(2), 0.7);
  ASSERT_EQ(net.wall_contact_count(), 1u);
  EXPECT_EQ(net.wall_contact_wall(0), topology::Wall::ZPlus);
  EXPECT_EQ(net.id(net.wall_contact_particle(0)), 42);
}

TEST(ContactReader, ColumnsHeaderNamesTheExtraColumns) {
  auto net = parse("# columns: i j force fx fy tangential normal\n1 2 5 3 4 0.5 4.9\n");
  EXPECT_DOUBLE_EQ(net.normal_force(0), 4.9);
  EXPECT_DOUBLE_EQ(net.tangential_force(0), 0.5);
}

TEST(ContactReader, ZeroForcesAreLegal) {
  auto net = parse("1 2 0\n2 3 0.0\n");
  EXPECT_EQ(net.contact_count(), 2u);
  EXPECT_EQ(net.force(0), 0.0);
}

TEST(ContactReader, SubnormalForcesParse) {
  auto net = parse("1 2 4e-320\n");
  EXPECT_GT(net.force(0), 0.0);
}

TEST(ContactReader, NonNumericField) {
  EXPECT_EQ(error_of("1 2 1.0\n1 3 abc\n"), "net.contacts:2: field 3: force 'abc' is not a number");
  EXPECT_EQ(error_of("1 x 1.0\n"), "net.contacts:1: field 2: unknown wall name 'x' (walls are x- x+ y- y+ z- z+)");
  EXPECT_EQ(error_of("1.5 2 1.0\n"), "net.contacts:1: field 1: particle id '1.5' is not a non-negative integer");
  EXPECT_EQ(error_of("1 2 1.0 q\n"), "net.contacts:1: field 4: normal force 'q' is not a number");
  EXPECT_EQ(error_of("1 2 1.0 1 1 z\n"), "net.contacts:1: field 6: value 'z' is not a number");
  EXPECT_EQ(error_of("1 2 1.0x\n"), "net.contacts:1: field 3: force '1.0x' is not a number");
}

TEST(ContactReader, NaNInfiniteAndNegativeForces) {
  EXPECT_EQ(error_of("1 2 nan\n"), "net.contacts:1: field 3: force is NaN");
  EXPECT_EQ(error_of("\n1 2 inf\n"), "net.contacts:2: field 3: force 'inf' is infinite or out of range");
  EXPECT_EQ(error_of("1 2 1e999\n"), "net.contacts:1: field 3: force '1e999' is infinite or out of range");
  EXPECT_EQ(error_of("1 2 -0.5\n"), "net.contacts:1: field 3: force '-0.5' is negative");
  EXPECT_EQ(error_of("1 y- -2\n"), "net.contacts:1: field 3: force '-2' is negative");
}

TEST(ContactReader, NegativeIds) {
  EXPECT_EQ(error_of("-1 2 1.0\n"), "net.contacts:1: field 1: particle id '-1' is negative");
  EXPECT_EQ(error_of("99999999999999999999 2 1.0\n"),
            "net.contacts:1: field 1: particle id '99999999999999999999' is too large");
}

TEST(ContactReader, SelfContact) {
  EXPECT_EQ(error_of("1 2 1\n5 5 1.0\n"), "net.contacts:2: particle 5 is in contact with itself");
}

TEST(ContactReader, SameContactTwice) {
  EXPECT_EQ(error_of("1 2 1\n2 3 1\n# x\n3 2 4\n"),
            "net.contacts:4: contact between particles 2 and 3 appears twice (first on line 2)");
  EXPECT_EQ(error_of("1 2 1\n1 x- 1\n1 x- 2\n"),
            "net.contacts:3: contact of particle 1 with wall x- appears twice (first on line 2)");
  // The earliest duplicate in the file is the one reported.
  EXPECT_EQ(error_of("7 8 1\n1 2 1\n7 8 1\n2 1 1\n"),
            "net.contacts:3: contact between particles 7 and 8 appears twice (first on line 1)");
}

TEST(ContactReader, TooFewColumns) {
  EXPECT_EQ(error_of("1 2 1\n3 4\n"), "net.contacts:2: expected at least 3 fields (i j force), got 2");
  EXPECT_EQ(error_of("7\n"), "net.contacts:1: expected at least 3 fields (i j force), got 1");
}

TEST(ContactReader, EmptyFile) {
  EXPECT_EQ(error_of(""), "net.contacts: no contacts and no '# forcenet contacts' header (the file is empty or only comments); a network without contacts needs the header or a positions file");
  EXPECT_EQ(error_of("# only\n# comments\n\n"), "net.contacts: no contacts and no '# forcenet contacts' header (the file is empty or only comments); a network without contacts needs the header or a positions file");
}

TEST(ContactReader, UnknownWallName) {
  EXPECT_EQ(error_of("1 2 1\n1 w+ 1\n"), "net.contacts:2: field 2: unknown wall name 'w+' (walls are x- x+ y- y+ z- z+)");
  EXPECT_EQ(error_of("# dim 2\n1 z- 1\n"), "net.contacts:2: field 2: wall z- in a 2D network");
}

TEST(ContactReader, BadDimDirective) {
  EXPECT_EQ(error_of("# dim 4\n1 2 1\n"), "net.contacts:1: dimension must be 2 or 3, got '4'");
}

TEST(ContactReader, UnreadableFile) {
  try {
    read_contact_file("/nonexistent/forcenet/net.contacts");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/forcenet/net.contacts: cannot open: No such file or directory");
  }
  try {
    read_contact_file(std::filesystem::temp_directory_path());
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
}

TEST(PositionsReader, FixesParticlesDimensionAndGeometry) {
  auto base = parse_positions("# columns: id x y z r\n5 0 0 0 0.5\n9 1 0 0 0.7\n2 0 1 0 0.5\n");
  EXPECT_EQ(base.dim(), 3);
  auto net = parse("9 5 1.0\n5 2 2.0\n", std::move(base));
  EXPECT_EQ(net.particle_count(), 3u);
  EXPECT_TRUE(net.has_geometry());
  EXPECT_EQ(net.ids()[0], 5);  // positions-file order
  EXPECT_DOUBLE_EQ(net.radius(1), 0.7);
}

TEST(PositionsReader, ContactsMustNameKnownParticles) {
  auto base = parse_positions("1 0 0 0.5\n2 1 0 0.5\n");
  try {
    parse("1 2 1\n2 3 1\n", std::move(base));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "net.contacts:2: particle 3 is not in the positions file");
  }
}

TEST(PositionsReader, DimensionMustAgree) {
  auto base = parse_positions("1 0 0 0.5\n2 1 0 0.5\n");
  EXPECT_THROW(parse("# dim 3\n1 2 1\n", std::move(base)), ParseError);
}

TEST(PositionsReader, BadLines) {
  auto message = [](const std::string& text) {
    try {
      parse_positions(text);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("1 0 0\n"), "net.positions:1: expected 4 fields (id x y r) or 5 (id x y z r), got 3");
  EXPECT_EQ(message("1 0 0 1\n2 0 0 0 1\n"), "net.positions:2: expected 4 fields as on line 1, got 5");
  EXPECT_EQ(message("1 0 0 0\n"), "net.positions:1: field 4: radius '0' is not positive");
  EXPECT_EQ(message("1 nan 0 1\n"), "net.positions:1: field 2: coordinate is NaN");
  EXPECT_EQ(message("1 0 0 1\n1 2 0 1\n"), "net.positions:2: particle id 1 appears twice");
  EXPECT_EQ(message(""), "net.positions: no particles (the file is empty)");
}

TEST(ContactWriter, RoundTripsExactly) {
  auto net = parse_positions("3 0.1 0.2 0.30000000000000004\n8 1e-17 2 0.5\n11 1 1 0.25\n");
  net = parse("3 8 0.1 0.09 0.02\n8 11 1.2345678901234567e-300 1e-300 2e-301\n11 y+ 7 6 1\n", std::move(net));
  std::ostringstream contacts, positions;
  write_contacts(contacts, net, "test");
  write_positions(positions, net);
  auto again = parse(contacts.str(), parse_positions(positions.str()));
  ASSERT_EQ(again.contact_count(), net.contact_count());
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    EXPECT_EQ(again.force(c), net.force(c));
    EXPECT_EQ(again.normal_force(c), net.normal_force(c));
    EXPECT_EQ(again.tangential_force(c), net.tangential_force(c));
  }
  EXPECT_EQ(again.wall_contact_count(), 1u);
  EXPECT_EQ(again.radius(0), 0.30000000000000004);
  EXPECT_EQ(again.position(1)[0], 1e-17);
  EXPECT_EQ(again.dim(), 2);
}

TEST(Companion, FindsThePositionsFileBesideTheContacts) {
  const auto dir = std::filesystem::temp_directory_path() / ("forcenet-companion-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.contacts") << "1 2 1\n";
  EXPECT_FALSE(companion_positions(dir / "a.contacts").has_value());
  std::ofstream(dir / "a.positions") << "1 0 0 1\n2 1 0 1\n";
  EXPECT_EQ(companion_positions(dir / "a.contacts"), dir / "a.positions");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace forcenet::io

namespace forcenet::io {
namespace {

// Ids too sparse for the flat id table move the network to its hash map
// mid-file; indices, lookups and messages stay what they were.
TEST(ContactReader, SparseIdsSwitchToTheHashMapMidFile) {
  const auto net = parse("1 2 1\n2 3 1\n3 900000000000 2\n900000000000 1 3\n");
  ASSERT_EQ(net.particle_count(), 4u);
  EXPECT_EQ(net.id(3), 900000000000);
  EXPECT_EQ(net.find(900000000000), std::optional<ParticleIndex>(3));
  EXPECT_EQ(net.find(2), std::optional<ParticleIndex>(1));
  EXPECT_EQ(net.find(4), std::nullopt);
  EXPECT_EQ(error_of("1 2 1\n5 900000000000 1\n2 1 1\n"),
            "net.contacts:3: contact between particles 1 and 2 appears twice (first on line 1)");
  EXPECT_EQ(error_of("900000000000 7 1\n1 2 1\n7 900000000000 1\n"),
            "net.contacts:3: contact between particles 900000000000 and 7 appears twice (first on line 1)");
}

// Line numbers of repeated contacts across comments, blank lines, wall
// contacts and many records (the reader keeps only where lines skip).
TEST(ContactReader, RepeatedContactLinesAcrossSkippedLines) {
  std::string text = "# forcenet contacts\n";
  for (int k = 0; k < 5000; ++k) {
    text += std::to_string(k) + " " + std::to_string(k + 1) + " 1\n";
    if (k % 700 == 3) text += "\n# a comment\n" + std::to_string(k) + " y- 1\n";
  }
  // Line of record 4000: 1 header + 4001 records + 3 lines after each of k = 3, 703, ..., 3503 (6 of them).
  text += "4001 4000 2\n";
  EXPECT_EQ(error_of(text), "net.contacts:" + std::to_string(1 + 5000 + 3 * 8 + 1) +
                                ": contact between particles 4000 and 4001 appears twice (first on line " +
                                std::to_string(1 + 4001 + 3 * 6) + ")");
}

TEST(ContactNetwork, AddParticlesAndReserveKeepIdsAndRefuseRepeats) {
  topology::ContactNetwork net;
  net.reserve(10, 10);
  const std::vector<ParticleId> ids{5, 3, 8};
  net.add_particles(ids);
  EXPECT_EQ(net.find(3), std::optional<ParticleIndex>(1));
  EXPECT_EQ(net.particle(8), 2u);
  EXPECT_EQ(net.particle(1), 3u);
  const std::vector<ParticleId> again{9, 5};
  EXPECT_THROW(net.add_particles(again), InputError);
  const std::vector<ParticleId> far{1000000000000};
  net.add_particles(far);
  EXPECT_EQ(net.find(1000000000000), std::optional<ParticleIndex>(5));
  EXPECT_EQ(net.find(9), std::optional<ParticleIndex>(4));
  EXPECT_THROW(net.add_particle(3), InputError);
}

}  // namespace
}  // namespace forcenet::io
