// Index arithmetic near the limits of the index types (types.hpp,
// native/flag_complex.hpp): particle ids near INT64_MAX through the reader
// and the whole path, and simplex keys near 2^32 - 1.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"
#include "native/flag_complex.hpp"
#include "network_builders.hpp"

namespace forcenet::testing {
namespace {

namespace ft = topology;

TEST(StressLimits, ParticleIdsNearInt64MaxSurviveTheWholePath) {
  const std::int64_t top = std::numeric_limits<std::int64_t>::max();
  std::ostringstream text;
  text << top << ' ' << top - 1 << " 3\n" << top - 1 << ' ' << 0 << " 2\n" << 0 << ' ' << top << " 1\n";
  std::istringstream in(text.str());
  const auto net = io::read_contacts(in, "limits.contacts");
  ASSERT_EQ(net.particle_count(), 3u);
  EXPECT_EQ(net.id(0), top);
  EXPECT_EQ(net.id(1), top - 1);
  std::ostringstream back;
  io::write_contacts(back, net);
  EXPECT_NE(back.str().find(std::to_string(top) + " " + std::to_string(top - 1) + " 3"), std::string::npos);
  const auto r = ft::compute_persistence(net, raw_options(1), *ft::make_backend("native"));
  EXPECT_EQ(r.diagram(0).essential, std::vector<Force>{3});
  EXPECT_EQ(r.diagram(1).size(), 0u);  // the triangle is filled
}

TEST(StressLimits, ParticleIdBeyondInt64IsAnError) {
  std::istringstream in("9223372036854775808 1 1.0\n");
  try {
    io::read_contacts(in, "big.contacts");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("big.contacts:1: field 1: particle id '9223372036854775808' is too large"),
              std::string::npos)
        << e.what();
  }
}

TEST(StressLimits, SimplexKeysOrderCorrectlyNear32BitLimits) {
  using ft::native::SimplexKey;
  constexpr std::uint32_t top = std::numeric_limits<std::uint32_t>::max();
  // Triangles compare as one 64-bit word: the rank must dominate the vertex.
  const SimplexKey<2> a{{top - 1, top}}, b{{top, 0}}, c{{top, 1}};
  EXPECT_TRUE(a < b);
  EXPECT_TRUE(b < c);
  EXPECT_FALSE(c < a);
  EXPECT_TRUE(c > a);
  EXPECT_FALSE(b < b);
  const SimplexKey<3> d{{top, top, 0}}, e{{top, top, 1}}, f{{0, top, top}};
  EXPECT_TRUE(d < e);
  EXPECT_TRUE(f < d);
  EXPECT_TRUE(d == d);
  EXPECT_FALSE(d == e);
}

}  // namespace
}  // namespace forcenet::testing
