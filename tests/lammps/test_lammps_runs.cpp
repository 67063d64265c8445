// Real LAMMPS runs: a small 2D and a small 3D granular packing are simulated
// by Debian's lmp, their per-contact dumps read by forcenet, and the network
// checked against LAMMPS' own numbers: per-atom contact counts (compute
// contact/atom), per-atom pair virial (compute stress/atom), the virial
// pressure (compute pressure NULL pair) and the global sums of the normal and
// tangential forces (compute reduce), plus the floor contacts against the
// geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "forcenet/io/lammps.hpp"
#include "forcenet/io/snapshot_sources.hpp"
#include "lammps_run.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;
using topology::Wall;

struct Case {
  const char* script;
  int dim;
  bool periodic[3];
  Wall floor;
};

constexpr Case k2D{"in.granular2d", 2, {true, false, true}, Wall::YMinus};
constexpr Case k3D{"in.granular3d", 3, {true, true, false}, Wall::ZMinus};

io::LammpsOptions options_for(const Case& c) {
  io::LammpsOptions o;
  o.atoms.walls = {{c.floor, "f_floor"}};
  return o;
}

void check_against_lammps(const Case& c, const fs::path& dir) {
  const auto snapshots = io::read_lammps_dump(dir / "contacts.local", dir / "contacts.atoms", options_for(c));
  const auto atoms = read_raw_dump(dir / "contacts.atoms");
  const auto values = read_values(dir / "lammps.values");
  ASSERT_EQ(snapshots.size(), 3u);
  ASSERT_EQ(atoms.size(), 3u);
  ASSERT_EQ(values.size(), 3u);
  const int axis = topology::wall_axis(c.floor);
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    SCOPED_TRACE("snapshot " + std::to_string(k));
    const auto& s = snapshots[k];
    const auto& net = s.network;
    const auto& ref = atoms[k];
    ASSERT_TRUE(s.step.has_value());
    EXPECT_EQ(*s.step, values[k].step);
    EXPECT_EQ(*s.step, ref.step);
    EXPECT_EQ(net.dim(), c.dim);
    ASSERT_TRUE(net.has_geometry());
    ASSERT_EQ(net.particle_count(), ref.rows.size());
    ASSERT_TRUE(s.box.has_value());
    // A real packing, not an empty dump.
    EXPECT_GT(net.contact_count(), net.particle_count());

    // Distances between centres from forcenet's positions (minimum image in periodic dims).
    std::vector<double> virial(net.particle_count(), 0.0);
    double pressure = 0, sum_normal = 0, sum_tangential = 0;
    for (std::size_t e = 0; e < net.contact_count(); ++e) {
      const auto& a = net.position(net.contact_i(e));
      const auto& b = net.position(net.contact_j(e));
      double d2 = 0;
      for (int x = 0; x < c.dim; ++x) {
        const auto ax = static_cast<std::size_t>(x);
        double dx = a[ax] - b[ax];
        if (c.periodic[x]) {
          const double len = s.box->hi[ax] - s.box->lo[ax];
          dx -= len * std::round(dx / len);
        }
        d2 += dx * dx;
      }
      const double dist = std::sqrt(d2);
      EXPECT_LE(dist, net.radius(net.contact_i(e)) + net.radius(net.contact_j(e)));  // they overlap
      // The pair virial of a contact is r_ij . F_ij = dist * F_n: the tangential
      // part is perpendicular to r_ij. Half goes to each atom.
      virial[net.contact_i(e)] += 0.5 * dist * net.normal_force(e);
      virial[net.contact_j(e)] += 0.5 * dist * net.normal_force(e);
      pressure += dist * net.normal_force(e);
      sum_normal += net.normal_force(e);
      sum_tangential += net.tangential_force(e);
      EXPECT_DOUBLE_EQ(net.force(e), std::hypot(net.normal_force(e), net.tangential_force(e)));
    }
    double volume = 1;
    for (int x = 0; x < c.dim; ++x) volume *= s.box->hi[static_cast<std::size_t>(x)] - s.box->lo[static_cast<std::size_t>(x)];
    pressure /= c.dim * volume;
    EXPECT_NEAR(pressure, values[k].pressure, 1e-10 * std::abs(values[k].pressure));
    EXPECT_NEAR(sum_normal, values[k].sum_normal, 1e-10 * std::abs(values[k].sum_normal));
    EXPECT_NEAR(sum_tangential, values[k].sum_tangential, 1e-10 * std::abs(values[k].sum_tangential));

    // Per atom, by id: contact count and the trace of the pair virial.
    const auto degrees = net.degrees(false);
    const int id = ref.col("id"), cc = ref.col("c_cc"), flag = ref.col("f_floor[1]"), radius = ref.col("radius");
    const int pos = ref.col(std::string(1, "xyz"[axis]));
    const int s1 = ref.col("c_sa[1]"), s2 = ref.col("c_sa[2]"), s3 = ref.col("c_sa[3]");
    std::size_t total = 0, mismatched_degree = 0, mismatched_virial = 0, floor_contacts = 0;
    std::vector<char> on_floor(net.particle_count(), 0);
    for (std::size_t w = 0; w < net.wall_contact_count(); ++w) {
      EXPECT_EQ(net.wall_contact_wall(w), c.floor);
      EXPECT_GT(net.wall_contact_force(w), 0.0);
      on_floor[net.wall_contact_particle(w)] = 1;
    }
    for (const auto& row : ref.rows) {
      const auto p = net.find(static_cast<ParticleId>(row[static_cast<std::size_t>(id)]));
      ASSERT_TRUE(p.has_value());
      const auto expected_degree = static_cast<std::size_t>(row[static_cast<std::size_t>(cc)]);
      total += expected_degree;
      if (degrees[*p] != expected_degree) ++mismatched_degree;
      const double lammps_virial = -(row[static_cast<std::size_t>(s1)] + row[static_cast<std::size_t>(s2)] +
                                     row[static_cast<std::size_t>(s3)]);
      if (std::abs(virial[*p] - lammps_virial) > 1e-10 * (std::abs(lammps_virial) + 1e-300)) ++mismatched_virial;
      // The floor is the plane coord = 0: an atom touches it iff coord < radius.
      const bool touches = row[static_cast<std::size_t>(pos)] < row[static_cast<std::size_t>(radius)];
      EXPECT_EQ(touches, on_floor[*p] == 1) << "atom " << net.id(*p);
      EXPECT_EQ(row[static_cast<std::size_t>(flag)] > 0, on_floor[*p] == 1);
      floor_contacts += touches;
    }
    EXPECT_EQ(mismatched_degree, 0u);
    EXPECT_EQ(mismatched_virial, 0u);
    EXPECT_EQ(2 * net.contact_count(), total);
    EXPECT_EQ(net.wall_contact_count(), floor_contacts);
    EXPECT_GT(floor_contacts, 3u);
  }
}

// The per-timestep files of the run, read as a directory, give the same networks.
void check_directory_matches(const Case& c, const fs::path& dir) {
  io::SourceOptions so;
  so.lammps = options_for(c);
  auto source = io::open_snapshot_source(dir / "steps", so);
  const auto whole = io::read_lammps_dump(dir / "contacts.local", dir / "contacts.atoms", options_for(c));
  std::size_t k = 0;
  while (auto s = source->next()) {
    ASSERT_LT(k, whole.size());
    EXPECT_EQ(s->step, whole[k].step);
    const auto& a = s->network;
    const auto& b = whole[k].network;
    ASSERT_EQ(a.contact_count(), b.contact_count());
    ASSERT_EQ(a.particle_count(), b.particle_count());
    EXPECT_EQ(a.wall_contact_count(), b.wall_contact_count());
    for (std::size_t e = 0; e < a.contact_count(); ++e) {
      EXPECT_EQ(a.id(a.contact_i(e)), b.id(b.contact_i(e)));
      EXPECT_EQ(a.force(e), b.force(e));
    }
    ++k;
  }
  EXPECT_EQ(k, 3u);
}

TEST(LammpsRun, Packing2DMatchesLammpsOwnNumbers) {
  const auto dir = run_lammps(k2D.script, "lammps-2d");
  if (::testing::Test::HasFailure()) return;
  check_against_lammps(k2D, dir);
  check_directory_matches(k2D, dir);
}

TEST(LammpsRun, Packing3DMatchesLammpsOwnNumbers) {
  const auto dir = run_lammps(k3D.script, "lammps-3d");
  if (::testing::Test::HasFailure()) return;
  check_against_lammps(k3D, dir);
  check_directory_matches(k3D, dir);
}

// The path of docs/lammps.md for large systems: LAMMPS on two MPI ranks
// (mpirun comes with Debian's lammps, via mpi-default-bin). The dumps are
// gathered from both ranks, rows in another order; the checks are the same.
TEST(LammpsRun, Packing2DUnderMpirunMatchesLammpsOwnNumbers) {
  const auto dir = run_lammps(k2D.script, "lammps-2d-mpi", "mpirun --allow-run-as-root --oversubscribe -np 2");
  if (::testing::Test::HasFailure()) return;
  check_against_lammps(k2D, dir);
}

}  // namespace
}  // namespace forcenet::testing
