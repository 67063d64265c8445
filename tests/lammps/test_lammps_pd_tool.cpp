// pd-tool on the output of a real LAMMPS run: `diagrams` on a dump equals
// `diagrams` on the same network written as a plain contact file, `series` is
// byte-identical serial and parallel, and `vtk` writes a file VTK's own reader
// loads with the expected counts and values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "lammps_run.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

const std::string kPdTool = PD_TOOL;
const std::string kWall = " --lammps-wall y-=f_floor";

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The network of one dump, written in the plain format by the test's own
// parser: force = |F_n n + F_t| = hypot(normal, p4); floor contacts as y-.
void write_plain(const fs::path& local, const fs::path& atoms, const fs::path& out, int dim = 2) {
  const auto contacts = read_raw_dump(local).at(0);
  const auto particles = read_raw_dump(atoms).at(0);
  std::ofstream c(out.string() + ".contacts"), p(out.string() + ".positions");
  c << "# dim " << dim << "\n";
  const char* floor = dim == 2 ? " y- " : " z- ";
  const int i = contacts.col("c_cid[1]"), j = contacts.col("c_cid[2]"), n = contacts.col("c_cpf[1]"),
            t = contacts.col("c_cpf[5]");
  for (const auto& r : contacts.rows)
    c << static_cast<long long>(r[static_cast<std::size_t>(i)]) << ' ' << static_cast<long long>(r[static_cast<std::size_t>(j)])
      << ' ' << g17(std::hypot(r[static_cast<std::size_t>(n)], r[static_cast<std::size_t>(t)])) << '\n';
  const int id = particles.col("id"), x = particles.col("x"), y = particles.col("y"), z = particles.col("z"),
            rad = particles.col("radius"),
            flag = particles.col("f_floor[1]"), fx = particles.col("f_floor[2]"), fy = particles.col("f_floor[3]"),
            fz = particles.col("f_floor[4]");
  for (const auto& r : particles.rows) {
    auto at = [&](int k) { return r[static_cast<std::size_t>(k)]; };
    p << static_cast<long long>(at(id)) << ' ' << g17(at(x)) << ' ' << g17(at(y)) << ' ';
    if (dim == 3) p << g17(at(z)) << ' ';
    p << g17(at(rad)) << '\n';
    if (at(flag) > 0)
      c << static_cast<long long>(at(id)) << floor << g17(std::sqrt(at(fx) * at(fx) + at(fy) * at(fy) + at(fz) * at(fz))) << '\n';
  }
}

const fs::path& run2d() {
  static const fs::path dir = run_lammps("in.granular2d", "lammps-pd-tool");
  return dir;
}

TEST(LammpsPdTool, DiagramsOfDumpEqualDiagramsOfPlainContactFile) {
  const auto& dir = run2d();
  if (::testing::Test::HasFailure()) return;
  const auto local = dir / "steps" / "contacts.9000.local";
  write_plain(local, dir / "steps" / "contacts.9000.atoms", dir / "plain");
  for (const std::string options : {"", " --format csv", " --three-cycles keep --normalize none", " --rattlers keep"}) {
    SCOPED_TRACE(options);
    const auto from_dump = run_command(kPdTool + " diagrams " + shell_quote(local.string()) + kWall + options);
    const auto from_plain = run_command(kPdTool + " diagrams " + shell_quote((dir / "plain.contacts").string()) + options);
    ASSERT_EQ(from_dump.exit_code, 0) << from_dump.err;
    ASSERT_EQ(from_plain.exit_code, 0) << from_plain.err;
    EXPECT_GT(from_dump.out.size(), 1000u);
    EXPECT_EQ(from_dump.out, from_plain.out);
  }
  // Without the wall option the floor contacts are missing, and rattler removal differs.
  const auto no_walls = run_command(kPdTool + " summary " + shell_quote(local.string()));
  const auto with_walls = run_command(kPdTool + " summary " + shell_quote(local.string()) + kWall);
  EXPECT_NE(no_walls.out.find("\"wall_contacts\": 0"), std::string::npos) << no_walls.out;
  EXPECT_EQ(with_walls.out.find("\"wall_contacts\": 0"), std::string::npos) << with_walls.out;
}

TEST(LammpsPdTool, DiagramsOfDumpEqualDiagramsOfPlainContactFile3D) {
  const auto dir = run_lammps("in.granular3d", "lammps-pd-tool-3d");
  if (::testing::Test::HasFailure()) return;
  const auto local = dir / "steps" / "contacts.9500.local";
  write_plain(local, dir / "steps" / "contacts.9500.atoms", dir / "plain", 3);
  for (const std::string options : {"", " --max-hom 1", " --three-cycles keep --format gudhi"}) {
    SCOPED_TRACE(options);
    const auto from_dump = run_command(kPdTool + " diagrams " + shell_quote(local.string()) +
                                       " --lammps-wall z-=f_floor" + options);
    const auto from_plain = run_command(kPdTool + " diagrams " + shell_quote((dir / "plain.contacts").string()) + options);
    ASSERT_EQ(from_dump.exit_code, 0) << from_dump.err;
    ASSERT_EQ(from_plain.exit_code, 0) << from_plain.err;
    EXPECT_GT(from_dump.out.size(), 1000u);
    EXPECT_EQ(from_dump.out, from_plain.out);
  }
  // Without --dim, the dimension came from the atom dump: 3, so H0..H2.
  const auto json = run_command(kPdTool + " diagrams " + shell_quote(local.string()) + " --lammps-wall z-=f_floor");
  EXPECT_NE(json.out.find("\"dim\":3"), std::string::npos);
  EXPECT_NE(json.out.find("{\"dim\":2,"), std::string::npos);
}

TEST(LammpsPdTool, SeriesIsByteIdenticalSerialAndParallel) {
  const auto& dir = run2d();
  if (::testing::Test::HasFailure()) return;
  const std::string base = kPdTool + " series " + shell_quote((dir / "contacts.local").string()) + kWall +
                           " --thresholds 0.5,1,2.5 -o ";
  const auto serial = run_command(base + shell_quote((dir / "serial.csv").string()) + " -j 1");
  const auto parallel = run_command(base + shell_quote((dir / "parallel.csv").string()) + " -j 3");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  // stderr is not a terminal here: no progress line (one updating line on a terminal).
  EXPECT_EQ(serial.err.find("pd-tool series:"), std::string::npos) << serial.err;
  const auto a = read_text(dir / "serial.csv"), b = read_text(dir / "parallel.csv");
  EXPECT_EQ(a, b);
  std::istringstream in(a);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("snapshot,label,step,time,rho,particles,rattlers_removed,contacts,wall_contacts,mean_force,Z,"
                           "B0_at_0,B1_at_0,B0_at_0.5,B1_at_0.5,B0_at_1,B1_at_1,B0_at_2.5,B1_at_2.5,TP0,TP1,",
                           0),
            0u)
      << lines[0];
  const char* steps[] = {"8500", "9000", "9500"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NE(lines[static_cast<std::size_t>(k + 1)].find(std::string(" step ") + steps[k] + "," + steps[k] + ","),
              std::string::npos)
        << lines[static_cast<std::size_t>(k + 1)];
  }
  // The per-timestep files as a directory: the same rows but for the label.
  const auto dir_run = run_command(kPdTool + " series -q " + shell_quote((dir / "steps").string()) + kWall +
                                   " --thresholds 0.5,1,2.5 -j 2");
  ASSERT_EQ(dir_run.exit_code, 0) << dir_run.err;
  auto strip_label = [](const std::string& csv) {
    std::istringstream s(csv);
    std::string out, l;
    while (std::getline(s, l)) {
      const auto a1 = l.find(','), a2 = l.find(',', a1 + 1);
      out += l.substr(0, a1) + l.substr(a2) + "\n";
    }
    return out;
  };
  EXPECT_EQ(strip_label(dir_run.out), strip_label(a));
}

TEST(LammpsPdTool, VtkFileLoadsInVtkReaderWithExpectedCountsAndValues) {
  const auto& dir = run2d();
  if (::testing::Test::HasFailure()) return;
  const auto local = dir / "steps" / "contacts.9500.local";
  const auto vtp = dir / "net.vtp";
  const auto r = run_command(kPdTool + " vtk " + shell_quote(local.string()) + kWall + " -o " + shell_quote(vtp.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto contacts = read_raw_dump(local).at(0);
  const auto atoms = read_raw_dump(dir / "steps" / "contacts.9500.atoms").at(0);
  const auto& a0 = atoms.rows.at(0);
  const auto& c0 = contacts.rows.at(0);
  auto at = [](const std::vector<double>& row, int k) { return row[static_cast<std::size_t>(k)]; };
  const std::string args = " " + std::to_string(atoms.rows.size()) + " " + std::to_string(contacts.rows.size()) + " " +
                           std::to_string(static_cast<long long>(at(a0, atoms.col("id")))) + " " +
                           g17(at(a0, atoms.col("radius"))) + " " + g17(at(a0, atoms.col("x"))) + " " +
                           g17(at(a0, atoms.col("y"))) + " " + g17(at(a0, atoms.col("z"))) + " " +
                           std::to_string(static_cast<long long>(at(c0, contacts.col("c_cid[1]")))) + " " +
                           std::to_string(static_cast<long long>(at(c0, contacts.col("c_cid[2]")))) + " " +
                           g17(std::hypot(at(c0, contacts.col("c_cpf[1]")), at(c0, contacts.col("c_cpf[5]"))));
  const auto check = run_command(std::string(FORCENET_PYTHON3) + " " + FORCENET_VTK_CHECK + " " +
                                 shell_quote(vtp.string()) + args);
  EXPECT_EQ(check.exit_code, 0) << "VTK check failed (python3-vtk9 is installed by scripts/install-deps.sh):\n"
                                << check.out << check.err;
  EXPECT_NE(check.out.find("ok: "), std::string::npos) << check.out;
}

// No LAMMPS needed: series over a directory of contact files with metadata
// comments, and bad input giving one line and exit code 2.
TEST(PdToolSeries, DirectoryOfContactFilesAndBadInput) {
  const auto dir = scratch_dir("pd-series-dir");
  const auto run = dir / "run";
  fs::create_directories(run);
  std::ofstream(run / "s10.contacts") << "# rho 0.84\n# step 10\n1 2 2\n2 3 1\n3 1 3\n3 4 0.5\n4 1 1\n";
  std::ofstream(run / "s9.contacts") << "# rho 0.80\n# step 9\n1 2 2\n2 3 1\n";
  const auto r = run_command(kPdTool + " series -q " + shell_quote(run.string()) + " --rattlers keep --thresholds 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("pd-tool series"), std::string::npos) << "-q prints no progress: " << r.err;
  EXPECT_EQ(r.out,
            "snapshot,label,step,time,rho,particles,rattlers_removed,contacts,wall_contacts,mean_force,Z,B0_at_0,B1_at_0,"
            "B0_at_1,B1_at_1,TP0,TP1,rough,weak,medium,strong\n"
            "0,s9.contacts,9,,0.8,3,0,2,0,1.5,1.3333333333333333,1,0,1,0,1.3333333333333333,0,0,0,1,0\n"
            "1,s10.contacts,10,,0.84,4,0,5,0,1.5,2.5,1,0,1,0,2,0,0,0,1,0\n");  // both 3-cycles are filled
  std::ofstream(run / "s11.contacts") << "1 2 x\n";
  const auto bad = run_command(kPdTool + " series -q " + shell_quote(run.string()) + " -o " +
                               shell_quote((dir / "out.csv").string()));
  EXPECT_EQ(bad.exit_code, 2);
  const std::string message = "pd-tool: " + (run / "s11.contacts").string() + ":1: field 3: force 'x' is not a number\n";
  ASSERT_GE(bad.err.size(), message.size());
  EXPECT_EQ(bad.err.substr(bad.err.size() - message.size()), message);
  EXPECT_FALSE(fs::exists(dir / "out.csv"));  // nothing half-written
  // VTK output needs positions.
  const auto vtk = run_command(kPdTool + " vtk " + shell_quote((run / "s9.contacts").string()) + " -o " +
                               shell_quote((dir / "x.vtp").string()));
  EXPECT_EQ(vtk.exit_code, 2);
  EXPECT_NE(vtk.err.find("VTK output needs the particles' positions"), std::string::npos) << vtk.err;
  EXPECT_FALSE(fs::exists(dir / "x.vtp"));
}

}  // namespace
}  // namespace forcenet::testing
