// MercuryDPM .fstat files as MercuryDPM writes them (issue 26): small files
// made for the tests, one trait each, laid out as BaseInteraction::writeToFStat
// writes its lines (t i j contact-point overlap tangential-overlap fn |ft|
// normal tangential-direction) under DPMBase::writeFstatHeader's three '#'
// lines.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "forcenet/error.hpp"
#include "forcenet/io/mercury.hpp"
#include "run_command.hpp"
#include "scratch_test.hpp"

namespace forcenet::io {
namespace {

namespace fs = std::filesystem;
using topology::Wall;

using Fstat = forcenet::testing::ScratchTest;

std::string header(const std::string& t, int marker, const std::string& box = "0 0 0 4 4 0") {
  return "# " + t + " " + std::to_string(marker) + "\n# " + box + "\n# 0.5 0.5 0 0 0 0\n";
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    return what;
  }
  ADD_FAILURE() << "no ParseError";
  return {};
}

// Two disks 0 and 1 pressed together, and 1 and 2, in 2D: each pair twice,
// the second listing with the normal and tangential directions negated.
// Pair (1, 2) has fn < 0: viscous damping outweighs the spring while the
// contact opens.
const std::string kPairs =
    "0.5 0 1 1.5 1 0 0.01 0.001 3 4 1 0 0 0 1 0\n"
    "0.5 1 0 1.5 1 0 0.01 0.001 3 4 -1 -0 -0 -0 -1 -0\n"
    "0.5 1 2 2.5 1 0 0.002 0 -0.6 0.8 1 0 0 0 1 0\n"
    "0.5 2 1 2.5 1 0 0.002 0 -0.6 0.8 -1 -0 -0 -0 -1 -0\n";

TEST_F(Fstat, SignedNormalForceIsReadAndTheTotalForceIsTheDefault) {
  const auto p = write("signed.fstat", header("0.5", 1) + kPairs);
  FstatSource source(p);
  const auto s = source.next();
  ASSERT_TRUE(s);
  const auto& net = s->network;
  ASSERT_EQ(net.contact_count(), 2u);
  EXPECT_DOUBLE_EQ(net.force(0), 5.0);           // sqrt(3^2 + 4^2)
  EXPECT_DOUBLE_EQ(net.force(1), 1.0);           // sqrt(0.6^2 + 0.8^2)
  EXPECT_DOUBLE_EQ(net.normal_force(1), -0.6);   // kept signed
  EXPECT_DOUBLE_EQ(net.tangential_force(1), 0.8);
  EXPECT_EQ(source.counts().negative_normal, 1u);
  EXPECT_EQ(source.counts().left_out_negative, 0u);
  EXPECT_FALSE(source.next());
}

TEST_F(Fstat, NormalForceChoices) {
  const auto p = write("choices.fstat", header("0.5", 1) + kPairs);
  FstatOptions o;
  o.normal = FstatNormal::Signed;  // fn itself; the pulling contact is left out
  {
    FstatSource source(p, o);
    const auto net = source.next()->network;
    ASSERT_EQ(net.contact_count(), 1u);
    EXPECT_DOUBLE_EQ(net.force(0), 3.0);
    EXPECT_EQ(source.counts().negative_normal, 1u);
    EXPECT_EQ(source.counts().left_out_negative, 1u);
  }
  o.normal = FstatNormal::Clip;  // max(fn, 0): the pulling contact stays with force 0
  {
    const auto net = read_fstat(p, o).at(0).network;
    ASSERT_EQ(net.contact_count(), 2u);
    EXPECT_DOUBLE_EQ(net.force(0), 3.0);
    EXPECT_DOUBLE_EQ(net.force(1), 0.0);
  }
  o.normal = FstatNormal::Refuse;
  EXPECT_NE(error_of([&] { read_fstat(p, o); })
                .find("choices.fstat:6: field 9: normal force '-0.6' is negative (--fstat-normal refuse"),
            std::string::npos);
  EXPECT_EQ(parse_fstat_normal("clip", "--fstat-normal"), FstatNormal::Clip);
  EXPECT_THROW(parse_fstat_normal("abs", "--fstat-normal"), InputError);
  EXPECT_TRUE(parse_fstat_noncontact("keep", "--fstat-noncontact"));
  EXPECT_THROW(parse_fstat_noncontact("yes", "--fstat-noncontact"), InputError);
}

TEST_F(Fstat, NegativeOverlapLinesAreNotContactsUnlessKept) {
  // A liquid bridge between 2 and 3 (overlap -0.001, an attractive fn): an
  // interaction, not a contact.
  const auto p = write("bridge.fstat", header("0.5", 1) + kPairs +
                                           "0.5 2 3 3.5 1 0 -0.001 0 -0.02 0 1 0 0 0 0 0\n"
                                           "0.5 3 2 3.5 1 0 -0.001 0 -0.02 0 -1 -0 -0 -0 -0 -0\n");
  FstatSource source(p);
  const auto net = source.next()->network;
  EXPECT_EQ(net.contact_count(), 2u);
  EXPECT_EQ(source.counts().noncontact, 1u);
  EXPECT_EQ(source.counts().negative_normal, 1u);  // the bridge is not counted among the contacts
  FstatOptions keep;
  keep.keep_noncontact = true;
  FstatSource kept(p, keep);
  const auto all = kept.next()->network;
  ASSERT_EQ(all.contact_count(), 3u);
  EXPECT_DOUBLE_EQ(all.force(2), 0.02);
  EXPECT_EQ(kept.counts().noncontact, 1u);
  EXPECT_EQ(kept.counts().negative_normal, 2u);
}

TEST_F(Fstat, BothWriterVersions) {
  // Marker 1 (contact points) and marker 0, the older writer (centre points),
  // whose t column may hold the time each interaction began.
  const auto p = write("versions.fstat", header("0.5", 1) + kPairs + header("1", 0) +
                                             "0.25 0 1 1.5 1 0 0.01 0 2 0 1 0 0 0 0 0\n"
                                             "0.25 1 0 1.5 1 0 0.01 0 2 0 -1 0 0 0 0 0\n"
                                             "1 1 2 2.5 1 0 0.01 0 1 0 1 0 0 0 0 0\n");
  const auto snaps = read_fstat(p);
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0].time, 0.5);
  EXPECT_EQ(snaps[1].time, 1.0);  // the header's time, not the t column
  EXPECT_EQ(snaps[1].network.contact_count(), 2u);
  ASSERT_TRUE(snaps[0].box);
  EXPECT_EQ(snaps[0].box->hi[0], 4.0);
  // A row later than its block's header: a header is missing.
  const auto bad = write("late.fstat", header("0.5", 1) + "0.75 0 1 1.5 1 0 0.01 0 2 0 1 0 0 0 0 0\n");
  EXPECT_NE(error_of([&] { read_fstat(bad); })
                .find("late.fstat:4: time '0.75' is later than the time 0.5 of this block's header (line 1)"),
            std::string::npos);
  // Without headers, the t column separates nothing: one block, one time.
  const auto bare = write("bare.fstat", "0 0 1 1.5 1 0 0.01 0 2 0 1 0 0 0 0 0\n1 1 2 2.5 1 0 0.01 0 1 0 1 0 0 0 0 0\n");
  EXPECT_NE(error_of([&] { read_fstat(bare); })
                .find("bare.fstat:2: time '1' differs from the time of this block's first contact (line 1) and no '#' "
                      "header line separates them"),
            std::string::npos);
}

TEST_F(Fstat, TwoAndThreeDimensions) {
  // A 2D run still writes three components, all z = 0.
  EXPECT_EQ(read_fstat(write("two.fstat", header("0.5", 1) + kPairs)).at(0).network.dim(), 2);
  const auto three = write("three.fstat", header("0", 1, "0 0 0 4 4 4") +
                                              "0 0 1 1 1 1.5 0.01 0 2 0 0 0 1 1 0 0\n"
                                              "0 1 0 1 1 1.5 0.01 0 2 0 0 0 -1 -1 0 0\n" +
                                              header("1", 1, "0 0 0 4 4 4") +
                                              "1 0 1 1 1 0 0.01 0 2 0 1 0 0 0 1 0\n"
                                              "1 1 0 1 1 0 0.01 0 2 0 -1 0 0 0 -1 0\n");
  const auto snaps = read_fstat(three);
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0].network.dim(), 3);
  EXPECT_EQ(snaps[1].network.dim(), 3);  // a 3D run stays 3D when one block lies in z = 0
}

TEST_F(Fstat, PeriodicImagesAndFixedPartnersAreListedOnce) {
  // 0-1 twice; 1-7 once (7 is fixed: MercuryDPM writes no line from its
  // side); 2-9 once (9 is the periodic image of a particle). Each is one
  // contact.
  const auto p = write("once.fstat", header("0.5", 1) +
                                         "0.5 0 1 1.5 1 0 0.01 0 1 0 1 0 0 0 0 0\n"
                                         "0.5 1 0 1.5 1 0 0.01 0 1 0 -1 0 0 0 0 0\n"
                                         "0.5 1 7 1.5 2 0 0.01 0 2 0 0 1 0 0 0 0\n"
                                         "0.5 2 9 3.5 1 0 0.01 0 3 0 1 0 0 0 0 0\n"
                                         "0.5 2 1 2.5 1 0 0.01 0 4 0 -1 0 0 0 0 0\n"
                                         "0.5 1 2 2.5 1 0 0.01 0 4 0 1 0 0 0 0 0\n");
  const auto net = read_fstat(p).at(0).network;
  ASSERT_EQ(net.contact_count(), 4u);
  std::vector<double> forces(net.forces().begin(), net.forces().end());
  std::sort(forces.begin(), forces.end());
  EXPECT_EQ(forces, (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(Fstat, WallsAreWallContacts) {
  // j = -1 is wall 0, j = -2 wall 1 (j = -index - 1), listed once each.
  const auto p = write("walls.fstat", header("0.5", 1) + kPairs +
                                          "0.5 0 -1 1 0 0 0.01 0 2 0 0 -1 0 0 0 0\n"
                                          "0.5 2 -2 3 2 0 0.01 0 1 0 0 1 0 0 0 0\n");
  const auto net = read_fstat(p).at(0).network;
  ASSERT_EQ(net.wall_contact_count(), 2u);
  EXPECT_EQ(net.wall_contact_wall(0), Wall::YMinus);
  EXPECT_EQ(net.wall_contact_wall(1), Wall::YPlus);
  FstatOptions named;
  named.walls = {{-1, Wall::XMinus}, {-2, Wall::XPlus}};
  EXPECT_EQ(read_fstat(p, named).at(0).network.wall_contact_wall(1), Wall::XPlus);
  // A wall contact is listed once by MercuryDPM.
  const auto twice = write("twice.fstat", header("0.5", 1) + kPairs +
                                              "0.5 0 -1 1 0 0 0.01 0 2 0 0 -1 0 0 0 0\n"
                                              "0.5 0 -1 1 0 0 0.01 0 2 0 0 -1 0 0 0 0\n");
  EXPECT_NE(error_of([&] { read_fstat(twice); })
                .find("twice.fstat:9: contact of particle 0 with wall j = -1 appears twice (first on line 8)"),
            std::string::npos);
}

TEST_F(Fstat, TheTwoListingsOfAPairMustAgree) {
  const auto err = [&](const std::string& second) {
    const auto p = write("disagree.fstat", header("0.5", 1) + "0.5 0 1 1.5 1 0 0.01 0 3 4 1 0 0 0 1 0\n" + second);
    return error_of([&] { read_fstat(p); });
  };
  EXPECT_NE(err("0.5 1 0 1.5 1 0 0.01 0 2 4 -1 0 0 0 -1 0\n")
                .find("disagree.fstat:5: the two listings of the contact between particles 0 and 1 disagree on the "
                      "normal force (3 on line 4, 2 on line 5)"),
            std::string::npos);
  EXPECT_NE(err("0.5 1 0 1.5 1 0 0.02 0 3 4 -1 0 0 0 -1 0\n").find("disagree on the overlap (0.01 on line 4, 0.02 on line 5)"),
            std::string::npos);
  EXPECT_NE(err("0.5 1 0 1.5 1 0 0.01 0 3 4 1 0 0 0 1 0\n")
                .find("disagree on the normal (line 5's is not the negative of line 4's)"),
            std::string::npos);
  EXPECT_NE(err("0.5 1 0 1.5 1 0 0.01 0 3 4 -1 0 0 0 -1 0\n0.5 0 1 1.5 1 0 0.01 0 3 4 1 0 0 0 1 0\n")
                .find("disagree.fstat:6: contact between particles 0 and 1 appears more than twice (first on line 4)"),
            std::string::npos);
}

TEST_F(Fstat, AnEmptyBlockIsASnapshotWithoutContacts) {
  // MercuryDPM writes the header of every output step, contacts or not.
  const auto p = write("empty.fstat", header("0", 1) + header("0.5", 1) + kPairs);
  const auto snaps = read_fstat(p);
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0].network.contact_count(), 0u);
  EXPECT_EQ(snaps[0].time, 0.0);
  EXPECT_EQ(snaps[1].network.contact_count(), 2u);
}

}  // namespace
}  // namespace forcenet::io
