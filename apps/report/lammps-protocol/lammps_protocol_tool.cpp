// lammps-protocol: the two forcenet ends of a LAMMPS run of the paper's
// protocol (apps/report/lammps-protocol/README.md).
//
//   setup    writes the start of a compress-demo preset and seed (the same
//            particles, radii, masses, grid positions and velocities that
//            compress-demo starts from) as a LAMMPS data file, and the
//            protocol's numbers and the contact law converted to
//            gran/hertz/history as LAMMPS variables (params.in), which
//            in.protocol reads.
//   measure  reads the per-stage dumps the LAMMPS run wrote with forcenet's
//            LAMMPS reader, measures each stage as compress-demo measures its
//            own (ensemble::measure_snapshot: Z_all, Z without rattlers,
//            percolation at F_th = 0) and writes stages.csv.
//
// Exit codes: 0 success, 2 bad input or usage (one line naming the file and
// the problem; nothing half-written), 1 anything else.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/snapshot_sources.hpp"

namespace fs = std::filesystem;
namespace dem = forcenet::dem;
using forcenet::InputError;

namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

struct SetupArgs {
  std::string preset = "2d-hertz", size = "small";
  std::uint64_t seed = 1;
  std::size_t count = 0;        // 0: the preset's
  double box_side = 0;          // 0: the preset's
  std::uint64_t relax_window = 0;  // 0: the preset's
  double rho_max = 0;           // 0: the preset's
  double reference_overlap = 0.03;
  long restart_windows = -1;    // -1: by size (paper 4, small 0)
  std::string out;
};

// forcenet's contact law in gran/hertz/history's terms. LAMMPS writes the
// Hertz pair force as sqrt(R x) [K_n x - m_eff g_n v_n] (normal) and
// -sqrt(R x) [K_t xi + m_eff g_t v_t] (tangential), R and m_eff the reduced
// radius and mass of the pair (for a wall: the particle's); forcenet as
// k_n x^1.5 - c_n v_n and -k_t x^0.5 xi - c_t v_t with c = min(gamma x^0.5
// m_bar, damping cap). One coefficient set serves every pair, so:
//  - K_n = k_n / sqrt(R_ref), K_t = k_t / sqrt(R_ref) with R_ref the reduced
//    radius of two mean disks (1/4; a wall: a mean disk's radius, 1/2), the
//    pair forcenet's gamma_n is calibrated for; other pairs are stiffer or
//    softer by sqrt(R / R_ref) (0.94-1.11 for the 1 : 1.4 mix).
//  - damping: LAMMPS cannot cap it, and forcenet's uncapped gamma_n (139)
//    makes LAMMPS' velocity Verlet lose its particles at the paper's dt
//    (/work FACTS: 1984 of 2000 atoms in 5000 steps). g_n is chosen so that
//    the damping rate c/m_eff of the reference pair at the reference overlap
//    equals forcenet's there (which is its cap, damping_limit / dt, at any
//    overlap above ~1e-3); g_t so that the tangential rate (with the
//    rotational inverse mass, 3 / m_eff for disks) equals it too, as
//    forcenet's capped tangential coefficient does.
struct Converted {
  double kn = 0, kt = 0, gn = 0, gt = 0;
};

Converted convert(const dem::ContactModel& m, double damping_limit, double dt, double r_ref, double m_ref,
                  double overlap) {
  Converted c;
  c.kn = m.k_n / std::sqrt(r_ref);
  c.kt = m.k_t / std::sqrt(r_ref);
  double rate_n = m.gamma_n * std::sqrt(overlap) / m_ref;
  if (damping_limit > 0) rate_n = std::min(rate_n, damping_limit / dt);
  c.gn = rate_n / std::sqrt(r_ref * overlap);
  constexpr double rotational = 3.0;  // (1 + m r^2 / I) for disks
  double rate_t = m.gamma_t * std::sqrt(overlap) / m_ref * rotational;
  if (damping_limit > 0) rate_t = std::min(rate_t, damping_limit / dt);
  c.gt = rate_t / rotational / std::sqrt(r_ref * overlap);
  return c;
}

void write_text(const fs::path& path, const std::string& text) {
  forcenet::io::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

int setup(const SetupArgs& a) {
  dem::Preset p = dem::make_preset(a.preset, a.size, a.seed);
  if (p.dim != 2) throw InputError("preset " + a.preset + ": the LAMMPS protocol driver runs the 2D presets only");
  if (a.count) p.packing.count = a.count;
  if (a.box_side > 0) p.packing.box_side = a.box_side;
  if (a.relax_window) p.protocol.relax_window = a.relax_window;
  if (a.rho_max > 0) p.protocol.rho_max = a.rho_max;
  if (!(a.reference_overlap > 0) || !(a.reference_overlap < 0.25))
    throw InputError("--reference-overlap " + num(a.reference_overlap) + " must lie in (0, 0.25)");
  if (a.restart_windows < -1)
    throw InputError("--restart-windows " + std::to_string(a.restart_windows) + " must be 0 or more");
  // Restart points inside a stage's relaxation (in.protocol): a paper-size
  // window takes 1-3 min here and a stage up to 40 windows, so every 4.
  const long restart_windows = a.restart_windows >= 0 ? a.restart_windows : (a.size == "paper" ? 4 : 0);
  const dem::Units units = dem::make_units(dem::MaterialParameters{}, p.law);
  dem::SimulationOptions so;  // compress-demo's defaults: damping limit, skin
  so.model = dem::make_contact_model(p.model, units);
  so.dt = p.dt;
  so.integrator = p.integrator;
  const dem::Packing packing = dem::make_packing(p.packing);
  // The protocol object checks the start as compress-demo's does and gives
  // the first target exactly as compress-demo computes it.
  dem::CompressionProtocol<2> proto(so, packing, p.protocol);
  const auto& sim = proto.simulation();
  const double first_target = proto.next_target();
  double area = 0;
  for (std::size_t i = 0; i < packing.size(); ++i) area += M_PI * packing.radius[i] * packing.radius[i];

  const Converted pair = convert(so.model, so.damping_limit, so.dt, 0.25, 0.5, a.reference_overlap);
  const Converted wall = convert(so.model, so.damping_limit, so.dt, 0.5, 1.0, a.reference_overlap);

  const fs::path dir(a.out);
  fs::create_directories(dir);
  std::ostringstream data;
  data.precision(17);
  data << "forcenet " << a.preset << " " << a.size << " seed " << a.seed
       << " start (lammps-protocol setup; units d_ave, m_bar, tau_c)\n\n"
       << packing.size() << " atoms\n2 atom types\n\n";
  // The box leaves room outside the walls (regions inside it move in).
  data << packing.lo[0] - 1 << ' ' << packing.hi[0] + 1 << " xlo xhi\n"
       << packing.lo[1] - 1 << ' ' << packing.hi[1] + 1 << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  double rmin = packing.radius[0], rmax = rmin;
  for (double r : packing.radius) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const double r = packing.radius[i], d = 2 * r;
    // This LAMMPS (29 Sep 2021) sets mass = density * 4/3 pi r^3 in 2D too.
    const double density = packing.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    data << i + 1 << ' ' << (r < 0.5 * (rmin + rmax) ? 1 : 2) << ' ' << d << ' ' << density << ' '
         << packing.position[i][0] << ' ' << packing.position[i][1] << " 0\n";
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < packing.size(); ++i)
    data << i + 1 << ' ' << packing.velocity[i][0] << ' ' << packing.velocity[i][1] << " 0 0 0 0\n";
  write_text(dir / "start.data", data.str());

  std::ostringstream v;
  v << "# lammps-protocol setup: " << a.preset << " " << a.size << " seed " << a.seed << " (" << packing.size()
    << " disks); read by in.protocol\n"
    << "variable N equal " << packing.size() << "\n"
    << "variable area equal " << num(area) << "\n"
    << "variable xlo0 equal " << num(sim.box_lo()[0]) << "\nvariable xhi0 equal " << num(sim.box_hi()[0]) << "\n"
    << "variable ylo0 equal " << num(sim.box_lo()[1]) << "\nvariable yhi0 equal " << num(sim.box_hi()[1]) << "\n"
    << "variable dt equal " << num(so.dt) << "\n"
    << "variable skin equal " << num(so.skin) << "\n"
    << "variable v0 equal " << num(p.protocol.wall_speed) << "\n"
    << "variable drho equal " << num(p.protocol.delta_rho) << "\n"
    << "variable rho_first equal " << num(first_target) << "\n"
    << "variable rho_max equal " << num(p.protocol.rho_max) << "\n"
    << "variable window equal " << p.protocol.relax_window << "\n"
    << "variable sample equal " << p.protocol.ke_sample_interval << "\n"
    << "variable ke_fluct equal " << num(p.protocol.ke_fluctuation) << "\n"
    << "variable ke_floor equal " << num(p.protocol.ke_floor) << "\n"
    << "variable max_windows equal " << p.protocol.max_relax_windows << "\n"
    << "variable restart_windows equal " << restart_windows << "\n"
    << "variable mu equal " << num(so.model.mu) << "\n"
    << "variable kn equal " << num(pair.kn) << "\nvariable kt equal " << num(pair.kt) << "\n"
    << "variable gn equal " << num(pair.gn) << "\nvariable gt equal " << num(pair.gt) << "\n"
    << "variable kn_wall equal " << num(wall.kn) << "\nvariable kt_wall equal " << num(wall.kt) << "\n"
    << "variable gn_wall equal " << num(wall.gn) << "\nvariable gt_wall equal " << num(wall.gt) << "\n";
  write_text(dir / "params.in", v.str());

  std::ostringstream s;
  s << "preset = " << a.preset << "\nsize = " << a.size << "\nseed = " << a.seed << "\ncount = " << packing.size()
    << "\nbox_side = " << num(p.packing.box_side) << "\nrho_start = " << num(sim.packing_fraction())
    << "\nrelax_window = " << p.protocol.relax_window << "\nrho_max = " << num(p.protocol.rho_max)
    << "\ndt = " << num(so.dt) << "\nwall_speed = " << num(p.protocol.wall_speed) << "\nforcenet_k_n = "
    << num(so.model.k_n) << "\nforcenet_gamma_n = " << num(so.model.gamma_n) << "\nforcenet_k_t = "
    << num(so.model.k_t) << "\nforcenet_gamma_t = " << num(so.model.gamma_t) << "\nforcenet_damping_limit = "
    << num(so.damping_limit) << "\nmu = " << num(so.model.mu) << "\nreference_overlap = " << num(a.reference_overlap)
    << "\nrestart_windows = " << restart_windows << "\nlammps_pair = gran/hertz/history " << num(pair.kn) << ' ' << num(pair.kt) << ' ' << num(pair.gn) << ' '
    << num(pair.gt) << ' ' << num(so.model.mu) << " 1 limit_damping\nlammps_wall = hertz/history " << num(wall.kn)
    << ' ' << num(wall.kt) << ' ' << num(wall.gn) << ' ' << num(wall.gt) << ' ' << num(so.model.mu)
    << " 1 limit_damping\n";
  write_text(dir / "setup.txt", s.str());
  return 0;
}

// stages.txt, one line per stage as in.protocol prints it:
// stage target rho ke ke_mean ke_std windows relaxed compression_steps relaxation_steps total_steps lammps_contacts
struct StageLine {
  int stage = 0;
  double target = 0, rho = 0, ke = 0, ke_mean = 0, ke_std = 0;
  long windows = 0, relaxed = 0, compression = 0, relaxation = 0, total = 0;
  double lammps_contacts = 0;
};

std::vector<StageLine> read_stage_lines(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::vector<StageLine> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    StageLine s;
    if (!(ss >> s.stage >> s.target >> s.rho >> s.ke >> s.ke_mean >> s.ke_std >> s.windows >> s.relaxed >>
          s.compression >> s.relaxation >> s.total >> s.lammps_contacts))
      throw InputError(path.string() + ":" + std::to_string(n) + ": expected 12 numbers (stage target rho ke ke_mean "
                                                                  "ke_std windows relaxed compression relaxation total "
                                                                  "contacts)");
    if (s.stage != static_cast<int>(out.size()))
      throw InputError(path.string() + ":" + std::to_string(n) + ": stage " + std::to_string(s.stage) + ", expected " +
                       std::to_string(out.size()));
    if (!(s.rho > 0 && s.rho < 1))
      throw InputError(path.string() + ":" + std::to_string(n) + ": packing fraction " + num(s.rho) +
                       " outside (0, 1)");
    out.push_back(s);
  }
  if (out.empty()) throw InputError(path.string() + ": no stage");
  return out;
}

// Pairs with centre distance below r_i + r_j, from the network's geometry
// (positions and radii of the atom dump), by a cell list of side 2 r_max.
std::size_t touching_pairs(const forcenet::topology::ContactNetwork& net) {
  const std::size_t n = net.particle_count();
  if (n == 0) return 0;
  double rmax = 0, lo[2] = {net.position(0)[0], net.position(0)[1]}, hi[2] = {lo[0], lo[1]};
  for (std::size_t i = 0; i < n; ++i) {
    const auto idx = static_cast<forcenet::ParticleIndex>(i);
    rmax = std::max(rmax, static_cast<double>(net.radius(idx)));
    for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], static_cast<double>(net.position(idx)[a])),
                                hi[a] = std::max(hi[a], static_cast<double>(net.position(idx)[a]));
  }
  if (!(rmax > 0)) throw InputError("the atom dump gives no radii");
  const double cell = 2 * rmax;
  const auto nx = static_cast<std::size_t>((hi[0] - lo[0]) / cell) + 1, ny = static_cast<std::size_t>((hi[1] - lo[1]) / cell) + 1;
  std::vector<std::vector<std::size_t>> cells(nx * ny);
  auto cx = [&](std::size_t i, int a) {
    return static_cast<std::size_t>((net.position(static_cast<forcenet::ParticleIndex>(i))[a] - lo[a]) / cell);
  };
  for (std::size_t i = 0; i < n; ++i) cells[cx(i, 0) * ny + cx(i, 1)].push_back(i);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto pi = static_cast<forcenet::ParticleIndex>(i);
    const std::size_t ci = cx(i, 0), cj = cx(i, 1);
    for (std::size_t a = ci ? ci - 1 : 0; a <= std::min(ci + 1, nx - 1); ++a)
      for (std::size_t b = cj ? cj - 1 : 0; b <= std::min(cj + 1, ny - 1); ++b)
        for (std::size_t j : cells[a * ny + b]) {
          if (j <= i) continue;
          const auto pj = static_cast<forcenet::ParticleIndex>(j);
          const double dx = net.position(pi)[0] - net.position(pj)[0], dy = net.position(pi)[1] - net.position(pj)[1];
          const double rs = net.radius(pi) + net.radius(pj);
          if (dx * dx + dy * dy < rs * rs) ++count;
        }
  }
  return count;
}

int measure(const std::string& dir_arg, const std::string& out_arg) {
  const fs::path dir(dir_arg);
  const auto stages = read_stage_lines(dir / "stages.txt");
  forcenet::ensemble::MeasureOptions mo;  // compress-demo --analyze's defaults
  std::ostringstream csv;
  csv << "stage,target_rho,rho,rho_reader,Z,Z_nr,rattlers,contacts,wall_contacts,lammps_contacts,percolating,mean_force,"
         "kinetic_energy,ke_mean,ke_std,relax_windows,relaxed,compression_steps,relaxation_steps,total_steps\n";
  for (const auto& s : stages) {
    char name[32];
    std::snprintf(name, sizeof name, "stage.%02d.local", s.stage);
    const fs::path local = dir / "dumps" / name;
    forcenet::io::SourceOptions so;
    using forcenet::topology::Wall;
    so.lammps.atoms.walls = {{Wall::XMinus, "f_wxlo"}, {Wall::XPlus, "f_wxhi"}, {Wall::YMinus, "f_wylo"},
                             {Wall::YPlus, "f_wyhi"}};
    auto source = forcenet::io::open_snapshot_source(local, so);
    auto snap = source->next();
    if (!snap) throw InputError(local.string() + ": no timestep");
    if (source->next()) throw InputError(local.string() + ": more than one timestep (one dump per stage expected)");
    auto m = forcenet::ensemble::measure_snapshot(snap->network, mo);
    const auto& net = snap->network;
    // Every touching pair of the atom dump must be a contact of the local
    // dump: counted here from the positions and radii alone (a cell list).
    const std::size_t touching = touching_pairs(net);
    if (net.contact_count() != touching)
      throw InputError(local.string() + ": " + std::to_string(net.contact_count()) +
                       " particle contacts read, but the atom dump has " + std::to_string(touching) +
                       " touching pairs");
    csv << s.stage << ',' << num(s.target) << ',' << num(s.rho) << ','
        << (snap->packing_fraction ? num(*snap->packing_fraction) : std::string()) << ',' << num(m.z_all) << ','
        << num(m.z) << ',' << m.rattlers << ',' << net.contact_count() << ',' << net.wall_contact_count() << ','
        << num(s.lammps_contacts) << ',' << (m.at_zero.percolating ? 1 : 0) << ',' << num(m.mean_force) << ','
        << num(s.ke) << ',' << num(s.ke_mean) << ',' << num(s.ke_std) << ',' << s.windows << ',' << s.relaxed << ','
        << s.compression << ',' << s.relaxation << ',' << s.total << '\n';
  }
  write_text(out_arg.empty() ? dir / "stages.csv" : fs::path(out_arg), csv.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lammps-protocol: set up and read a LAMMPS run of forcenet's compression protocol"};
  app.require_subcommand(1);
  SetupArgs sa;
  auto* su = app.add_subcommand("setup", "write DIR/start.data, DIR/params.in and DIR/setup.txt for in.protocol");
  su->add_option("--preset", sa.preset, "compress-demo preset (2D only: 2d-hertz, 2d-linear)");
  su->add_option("--size", sa.size, "small or paper");
  su->add_option("--seed", sa.seed, "the realization's seed (compress-demo --seed; run-NN of an ensemble is seed NN "
                                    "for base seed 1)");
  su->add_option("--count", sa.count, "particles (default: the preset's; a test's tiny system)");
  su->add_option("--box-side", sa.box_side, "box side in d_ave (default: the preset's)");
  su->add_option("--relax-window", sa.relax_window, "steps per kinetic-energy window (default: the preset's)");
  su->add_option("--rho-max", sa.rho_max, "last target (default: the preset's)");
  su->add_option("--reference-overlap", sa.reference_overlap,
                 "overlap (d_ave) at which LAMMPS' damping rate is matched to forcenet's (default 0.03)");
  su->add_option("--restart-windows", sa.restart_windows,
                 "a restart point every N relaxation windows inside a stage, 0: at the end of each stage only "
                 "(default: 4 for --size paper, else 0)");
  su->add_option("-o,--out-dir", sa.out, "output directory")->required();
  std::string mdir, mout;
  auto* me = app.add_subcommand("measure", "read DIR/stages.txt and DIR/dumps/stage.NN.local; write DIR/stages.csv");
  me->add_option("dir", mdir, "the run directory")->required();
  me->add_option("-o,--out", mout, "the CSV (default DIR/stages.csv)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? app.exit(e) : (app.exit(e), 2);
  }
  try {
    if (*su) return setup(sa);
    return measure(mdir, mout);
  } catch (const InputError& e) {
    std::cerr << "lammps-protocol: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lammps-protocol: " << e.what() << '\n';
    return 1;
  }
}
