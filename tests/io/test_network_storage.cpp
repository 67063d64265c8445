// How ContactNetwork stores what the readers give it: big arrays on 2 MB
// pages, the normal/tangential parts and the geometry only once some contact
// or particle has them. The answers must be those of a network that stored
// everything, at sizes where the arrays take the huge-page path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/huge_pages.hpp"

namespace forcenet::io {
namespace {

using topology::ContactNetwork;

// A chain 0-1-2-...: contact c joins c and c + 1 with force c + 0.5; the
// contacts from `parts_from` on carry normal 2c and tangential c / 4.
std::string chain(std::size_t contacts, std::size_t parts_from) {
  std::string text = "# forcenet contacts\n# dim 2\n";
  for (std::size_t c = 0; c < contacts; ++c) {
    text += std::to_string(c) + " " + std::to_string(c + 1) + " " + std::to_string(c) + ".5";
    if (c >= parts_from) text += " " + std::to_string(2 * c) + " " + std::to_string(c) + ".25";
    text += "\n";
  }
  return text;
}

TEST(NetworkStorage, BigFileWithoutPartsAnswersUnknown) {
  std::istringstream in(chain(100000, 100000));
  const ContactNetwork net = read_contacts(in, "chain");
  ASSERT_EQ(net.contact_count(), 100000u);
  ASSERT_EQ(net.particle_count(), 100001u);
  for (std::size_t c : {std::size_t{0}, std::size_t{65535}, std::size_t{99999}}) {
    EXPECT_EQ(net.id(net.contact_i(c)), static_cast<ParticleId>(c));
    EXPECT_EQ(net.id(net.contact_j(c)), static_cast<ParticleId>(c + 1));
    EXPECT_EQ(net.force(c), static_cast<double>(c) + 0.5);
    EXPECT_TRUE(std::isnan(net.normal_force(c)));
    EXPECT_TRUE(std::isnan(net.tangential_force(c)));
  }
  EXPECT_FALSE(net.has_geometry());
  EXPECT_EQ(net.position(12345), (std::array<Coord, 3>{0, 0, 0}));
  EXPECT_EQ(net.radius(12345), 0);
}

TEST(NetworkStorage, PartsThatStartLateLeaveTheEarlierContactsUnknown) {
  std::istringstream in(chain(90000, 70000));
  const ContactNetwork net = read_contacts(in, "chain");
  ASSERT_EQ(net.contact_count(), 90000u);
  for (std::size_t c : {std::size_t{0}, std::size_t{69999}}) {
    EXPECT_TRUE(std::isnan(net.normal_force(c))) << c;
    EXPECT_TRUE(std::isnan(net.tangential_force(c))) << c;
  }
  for (std::size_t c : {std::size_t{70000}, std::size_t{89999}}) {
    EXPECT_EQ(net.normal_force(c), static_cast<double>(2 * c)) << c;
    EXPECT_EQ(net.tangential_force(c), static_cast<double>(c) + 0.25) << c;
    EXPECT_EQ(net.force(c), static_cast<double>(c) + 0.5) << c;
  }
}

TEST(NetworkStorage, ContactChecksKeepTheirMessages) {
  ContactNetwork net(2);
  const auto a = net.add_particle(7), b = net.add_particle(9);
  auto message = [&](ParticleIndex i, ParticleIndex j, Force f) -> std::string {
    try {
      net.add_contact(i, j, f);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(message(a, 5, 1.0), "particle index 5 out of range (2 particles)");
  EXPECT_EQ(message(a, a, 1.0), "particle 7 is in contact with itself");
  EXPECT_EQ(message(a, b, -1.0), "contact force is negative");
  EXPECT_EQ(message(a, b, std::nan("")), "contact force is NaN");
  EXPECT_EQ(message(a, b, HUGE_VAL), "contact force is infinite");
  EXPECT_EQ(message(a, b, -0.0), "accepted");
  EXPECT_EQ(net.contact_count(), 1u);
}

TEST(NetworkStorage, GeometryStartsWithTheFirstParticleThatHasIt) {
  ContactNetwork net(2);
  for (ParticleId id = 0; id < 3; ++id) net.add_particle(id);
  net.set_geometry(1, {1.5, 2.5, 0}, 0.5);
  const auto late = net.add_particle(3);
  EXPECT_EQ(net.position(0), (std::array<Coord, 3>{0, 0, 0}));
  EXPECT_EQ(net.radius(0), 0);
  EXPECT_EQ(net.position(1), (std::array<Coord, 3>{1.5, 2.5, 0}));
  EXPECT_EQ(net.radius(1), 0.5);
  EXPECT_EQ(net.radius(late), 0);
  EXPECT_FALSE(net.has_geometry());
  for (ParticleIndex p : {ParticleIndex{0}, ParticleIndex{2}, late}) net.set_geometry(p, {0, 1, 0}, 1);
  EXPECT_TRUE(net.has_geometry());
  ContactNetwork copy = net;  // the flags travel with the arrays
  EXPECT_EQ(copy.position(1), (std::array<Coord, 3>{1.5, 2.5, 0}));
  EXPECT_TRUE(copy.has_geometry());
}

TEST(NetworkStorage, BigBlocksSitOnHugePageBoundaries) {
  std::vector<double, topology::detail::HugePageAllocator<double>> big(topology::detail::kHugeBlock / sizeof(double));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % topology::detail::kHugePage, 0u);
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = static_cast<double>(k);
  EXPECT_EQ(big.back(), static_cast<double>(big.size() - 1));
  std::vector<double, topology::detail::HugePageAllocator<double>> small(10, 1.0);
  small.resize(big.size() * 3, 2.0);  // grows across the threshold
  EXPECT_EQ(small[9], 1.0);
  EXPECT_EQ(small.back(), 2.0);
}

}  // namespace
}  // namespace forcenet::io
