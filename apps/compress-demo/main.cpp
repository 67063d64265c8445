// compress-demo: the paper's compression-and-relaxation protocol with the
// built-in DEM, a snapshot at every stage (plain contact + positions files),
// a per-stage table, and the topology summary of every snapshot. With
// --realizations R or --analyze it runs an ensemble instead (ensemble_run.cpp).
// Exit codes: 0 success, 2 bad input or usage, 1 any other failure.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <unistd.h>
#include <sys/resource.h>
#include <cstring>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/version.hpp"
#include "demo.hpp"
#include "eta.hpp"
#include "forcenet/dem/protocol.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/vtk_stage.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "run_log.hpp"

namespace fs = std::filesystem;
namespace dem = forcenet::dem;
namespace ft = forcenet::topology;

using compress_demo::Config;
using compress_demo::fingerprint;
using compress_demo::format_seconds;
using compress_demo::read_text;
using compress_demo::stage_name;
using compress_demo::ProtocolShape;
using compress_demo::RunLog;
using compress_demo::RunStatus;
using compress_demo::TimeLeft;
using compress_demo::die_of;
using compress_demo::pending_stop_signal;
using compress_demo::signal_name;
using forcenet::frontend::StageTopology;
using forcenet::frontend::StageWriter;

namespace {

// Thrown from the progress report when a stop signal is pending: it unwinds
// the stage (nothing of it is written) so the run can record why it ended.
struct Stopped {
  int signal;
};

// --vtk: the stage for ParaView as OUT/stage-NNN.vtp (docs/visualization.md,
// "DEM stages"), from the snapshot and the simulation it was taken of.
template <int D>
void write_stage_vtk(const fs::path& file, const dem::StageResult& r, const dem::Simulation<D>& sim) {
  auto stage = forcenet::io::vtk_stage_from_network(r.network);
  if (stage.positions.size() != sim.size())
    throw std::logic_error("the snapshot of stage " + std::to_string(r.stage) + " does not list every particle");
  stage.dim = D;
  stage.rho = r.rho;
  stage.step = sim.step_count();
  stage.time = sim.time();
  for (int a = 0; a < D; ++a) {
    stage.box_lo[a] = sim.box_lo()[a];
    stage.box_hi[a] = sim.box_hi()[a];
  }
  stage.walls = sim.options().walls;
  stage.kinetic_energy.resize(sim.size());
  for (std::size_t p = 0; p < sim.size(); ++p) stage.kinetic_energy[p] = sim.kinetic_energy(p);
  forcenet::io::write_vtk_stage_file(file, stage);
}

// OUT/stages.pvd over every stage of stages.csv (rows: stage,target_rho,rho,...)
// that has its .vtp: a run resumed with --vtk lists only the stages it wrote.
void write_stages_pvd(const fs::path& out, const std::vector<std::string>& rows) {
  std::vector<forcenet::io::PvdEntry> entries;
  for (const auto& row : rows) {
    const auto c1 = row.find(','), c2 = row.find(',', c1 + 1), c3 = row.find(',', c2 + 1);
    if (c3 == std::string::npos) continue;
    const std::string file = stage_name(std::stoul(row.substr(0, c1))) + ".vtp";
    if (fs::exists(out / file)) entries.push_back({std::stod(row.substr(c2 + 1, c3 - c2 - 1)), file});
  }
  forcenet::io::write_pvd_file(out / "stages.pvd", entries);
}

// --resume --refine-only: a run the DEM stopped in a stage (its progress.txt
// says "failed: stage ..."), whose checkpoint is that of its last completed
// stage and still holds the refinement's bracket, gets the refinement of its
// jamming jump as its last stage would have run it: OUT/refine.csv, and the
// checkpoint with the refinement done. The stages, the snapshots and
// progress.txt (so an ensemble still counts it as stopped by the DEM) stay as
// they are; the process's CPU goes to OUT/cpu.txt as an ensemble worker's
// would ("refined"), its banner to OUT/log.txt.
template <int D>
int refine_stopped_run(dem::CompressionProtocol<D>& proto, const Config& cfg, const dem::Preset& preset,
                       const fs::path& out) {
  const std::string state = compress_demo::last_state(out);
  if (state.rfind("failed: stage ", 0) != 0 && state.rfind("failed: refinement sub-stage ", 0) != 0)
    throw forcenet::InputError((out / "progress.txt").string() + ": --refine-only is for a run the DEM stopped in a "
                               "stage (state = failed: stage ...), not one whose state is '" + state + "'");
  if (proto.done()) throw forcenet::InputError(cfg.out_dir + ": the run finished; its refinement came with its last stage");
  const auto& f = proto.refinement();
  if (f.done) {
    std::fprintf(stderr, "%s: already refined (refine.csv)\n", cfg.out_dir.c_str());
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "refining the jamming jump of %s (stopped at: %s), from its checkpoint at stage %zu\n",
               cfg.out_dir.c_str(), state.c_str(), proto.stage());
  // progress.txt stays as the DEM left it, so the progress goes to stderr: a
  // line as each sub-stage starts and one a minute between. A stop signal
  // ends the refinement with nothing written (the checkpoint is as it was).
  auto last_line = t0;
  std::size_t last_sub_stage = 0;
  proto.set_progress(
      [&](const dem::ProtocolProgress& p) {
        if (const int sig = pending_stop_signal()) throw Stopped{sig};
        const auto now = std::chrono::steady_clock::now();
        if (p.sub_stage == last_sub_stage && now - last_line < std::chrono::seconds(60)) return;
        std::fprintf(stderr, "  %s (rho -> %.4f): rho %.5f, step %llu, %s\n",
                     compress_demo::progress_phase(p.sub_stage, p.relaxing, p.window).c_str(), p.target_rho, p.rho,
                     static_cast<unsigned long long>(p.step),
                     format_seconds(std::chrono::duration<double>(now - t0).count()).c_str());
        last_line = now;
        last_sub_stage = p.sub_stage;
      },
      1000);
  try {
    proto.refine_stopped();
  } catch (const Stopped& s) {
    die_of(s.signal);
  }
  if (!f.watched || !f.done) throw forcenet::Error(cfg.out_dir + ": no refinement: " + f.note);
  const std::string text = dem::refinement_csv(f);
  forcenet::io::write_file_atomically(out / "refine.csv", [&](std::ostream& o) { o << text; });
  const fs::path checkpoint = out / "checkpoint.bin";
  forcenet::io::write_file_atomically(checkpoint, [&](std::ostream& o) { proto.save(o); });
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  const double cpu = compress_demo::cpu_seconds(ru);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // As an ensemble worker's: its banner in log.txt, its CPU in cpu.txt.
  char banner[160];
  std::snprintf(banner, sizeof banner, "compress-demo %s (%s), seed %llu: --refine-only\n", preset.name.c_str(),
                preset.size.c_str(), static_cast<unsigned long long>(cfg.seed));
  { std::ofstream(out / "log.txt", std::ios::app) << banner; }
  compress_demo::append_cpu_line(out, "", cpu, wall, "refined");
  std::printf("%s: refined rho_J = %.4f (probes in [%.4f, %.4f], step %.4g, %zu sub-stages)%s\n", cfg.out_dir.c_str(),
              f.rho_j(), f.refined_lo, f.refined_hi, f.step, f.sub_stages.size(),
              f.note.empty() ? "" : ("; " + f.note).c_str());
  return 0;
}

template <int D>
int run(const Config& cfg, const dem::Preset& preset, const dem::SimulationOptions& so,
        const std::function<void()>& banner, double progress_seconds) {
  // The DEM checks every parameter when the protocol is built: do that
  // before anything is printed or created, so bad input leaves nothing behind.
  const dem::Packing packing = dem::make_packing(preset.packing);
  dem::CompressionProtocol<D> proto(so, packing, preset.protocol);
  // The directory, and its lock, before anything is printed: a run refused
  // because another process writes there says so in one line.
  const fs::path out(cfg.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw forcenet::InputError(out.string() + ": cannot create the output directory: " + ec.message());
  compress_demo::hold_directory_lock(out, "a run");
  banner();

  const std::string print = fingerprint(preset, so);
  const fs::path run_file = out / "run.txt", checkpoint = out / "checkpoint.bin", table = out / "stages.csv";
  // The size's nominal box is a lower bound: the initial grid of the largest
  // particles may need more (docs/dem.md, "Presets").
  std::size_t side = 1;
  while (static_cast<std::size_t>(std::pow(static_cast<double>(side), D) + 0.5) < packing.size()) ++side;
  const std::string grid = D == 2 ? std::to_string(side) + " x " + std::to_string(side)
                                  : std::to_string(side) + " x " + std::to_string(side) + " x " + std::to_string(side);
  std::fprintf(stderr,
               "%zu particles on a %s grid, start box %.4g d_ave (nominal %.4g)%s, rho0 = %.4f -> rho_max = %.4g in "
               "steps of %.3g; dt = %.4g tau_c (%s)\n",
               packing.size(), grid.c_str(), packing.hi[0], preset.packing.box_side,
               packing.hi[0] > preset.packing.box_side * (1 + 1e-9) ? ", widened to fit the grid" : "",
               proto.simulation().packing_fraction(), preset.protocol.rho_max, preset.protocol.delta_rho, so.dt,
               dem::integrator_name(so.integrator).c_str());
  std::vector<std::string> rows;
  if (cfg.resume) {
    if (!fs::exists(checkpoint)) throw forcenet::InputError(checkpoint.string() + ": no checkpoint to resume from");
    const std::string recorded = read_text(run_file);
    if (!dem::fingerprint_matches(compress_demo::without_build_lines(recorded), preset, so))
      throw forcenet::InputError(run_file.string() + ": the checkpoint was made with other parameters");
    std::ifstream in(checkpoint, std::ios::binary);
    proto.load(in);
    // Another binary continues the run: say so, and add it to run.txt, so the
    // data's builds stay on record (the trajectory is the same only if that
    // binary's DEM is).
    const auto builds = compress_demo::recorded_builds(recorded);
    if (builds.empty() || builds.back() != compress_demo::build_id()) {
      std::fprintf(stderr, "compress-demo: note: %s was made by build %s; build %s continues it at stage %zu\n",
                   run_file.string().c_str(), builds.empty() ? "(not recorded)" : builds.back().c_str(),
                   compress_demo::build_id(), proto.stage());
      forcenet::io::write_file_atomically(run_file, [&](std::ostream& o) {
        o << recorded << "resumed_build = " << compress_demo::build_id() << " at stage " << proto.stage() << "\n";
      });
    }
    // Keep the table rows of the stages that the checkpoint covers.
    std::istringstream old(fs::exists(table) ? read_text(table) : std::string());
    std::string line;
    std::getline(old, line);  // header
    while (rows.size() < proto.stage() && std::getline(old, line)) rows.push_back(line + "\n");
    std::fprintf(stderr, "resuming %s at stage %zu (step %llu)\n", cfg.out_dir.c_str(), proto.stage(),
                 static_cast<unsigned long long>(proto.simulation().step_count()));
  } else {
    forcenet::io::write_file_atomically(run_file, [&](std::ostream& o) { o << compress_demo::run_record(print); });
    fs::remove(checkpoint, ec);
  }
  if (cfg.refine_only) return refine_stopped_run(proto, cfg, preset, out);
  StageWriter writer(out, D);
  writer.keep_rows(std::move(rows));
  auto backend = ft::make_backend(ft::default_backend_name());
  auto& sim = proto.simulation();
  RunLog log(out / "progress.txt", progress_seconds);
  ProtocolShape shape;
  shape.dim = D;
  shape.particle_volume = sim.particle_volume();
  shape.wall_speed = preset.protocol.wall_speed;
  shape.dt = so.dt;
  shape.delta_rho = preset.protocol.delta_rho;
  shape.rho_max = preset.protocol.rho_max;
  shape.relax_window = preset.protocol.relax_window;
  TimeLeft time_left(shape, sim.step_count());
  RunStatus status;
  auto box_side = [&] { return sim.box_hi()[0] - sim.box_lo()[0]; };
  auto rate = [&](std::uint64_t step0) -> std::optional<double> {
    const double t = log.elapsed();
    if (t <= 0 || sim.step_count() <= step0) return std::nullopt;
    return static_cast<double>(sim.step_count() - step0) / t;
  };
  const std::uint64_t first_step = sim.step_count();
  proto.set_progress(
      [&](const dem::ProtocolProgress& p) {
        if (const int sig = pending_stop_signal()) throw Stopped{sig};
        status.stage = p.stage;
        status.target_rho = p.target_rho;
        status.phase = compress_demo::progress_phase(p.sub_stage, p.relaxing, p.window);
        status.step = p.step;
        status.rho = p.rho;
        status.steps_per_second = rate(first_step);
        status.seconds_left =
            time_left.seconds(box_side(), p.target_rho, p.relaxing ? p.window : 0, false, p.step, log.elapsed());
        log.update(status);
      },
      1000);
  dem::StageResult r;
  StageTopology topo;
  bool any = false;
  std::size_t ran = 0;
  try {
  while (!proto.done()) {
    if (cfg.stop_after != 0 && ran == cfg.stop_after) {
      std::fprintf(stderr, "stopping after %zu stage%s as asked (--stop-after); continue with --resume\n", ran,
                   ran == 1 ? "" : "s");
      log.end(status, "stopped after " + std::to_string(ran) + " stage" + (ran == 1 ? "" : "s") +
                          " as asked (--stop-after)");
      return 0;
    }
    r = proto.run_stage();
    ++ran;
    any = true;
    time_left.stage_done(r.relax_windows, r.total_steps, log.elapsed(), r.rho, r.mean_contact_number);
    status.stage = r.stage;
    status.target_rho = r.target_rho;
    status.phase = "snapshot and topology";
    status.step = r.total_steps;
    status.rho = r.rho;
    status.steps_per_second = rate(first_step);
    status.seconds_left = r.last ? std::optional<double>(0.0)
                                 : time_left.seconds(box_side(), r.target_rho, r.relax_windows, true, r.total_steps,
                                                     log.elapsed());
    log.update(status, true);
    const std::string base = stage_name(r.stage);
    writer.write_snapshot(r, StageWriter::provenance(preset.name, preset.size, cfg.seed, r));
    topo = cfg.topology ? forcenet::frontend::stage_topology(r.network, *backend) : StageTopology{};
    const auto& betti = topo.betti;
    const auto& tp = topo.tp;
    // B0..B2 and TP0..TP2 are empty, never 0, when they were not computed:
    // --no-topology, a stage without contacts, and B2/TP2 in 2D (docs/dem.md).
    writer.add_row(r, topo);
    if (cfg.vtk) {
      write_stage_vtk<D>(out / (base + ".vtp"), r, proto.simulation());
      write_stages_pvd(out, writer.rows());
    }
    writer.write_table();
    forcenet::io::write_file_atomically(checkpoint, [&](std::ostream& o) { proto.save(o); });
    status.phase = "stage " + std::to_string(r.stage) + " written";

    const double elapsed = log.elapsed();
    const std::string eta = r.last ? "done" : status.seconds_left ? format_seconds(*status.seconds_left) : "?";
    std::fprintf(stderr,
                 "[stage %2zu] rho %.4f  Z %.3f  <F> %.4g  KE %.3g  steps %llu (+%llu relax, %u window%s%s)  "
                 "elapsed %s  ETA %s\n",
                 r.stage, r.rho, r.mean_contact_number, r.mean_force, r.kinetic_energy,
                 static_cast<unsigned long long>(r.total_steps), static_cast<unsigned long long>(r.relaxation_steps),
                 r.relax_windows, r.relax_windows == 1 ? "" : "s", r.relaxed ? "" : ", NOT relaxed",
                 format_seconds(elapsed).c_str(), eta.c_str());
    if (topo.ok) {
      char tp2[64] = "";
      if (D == 3) std::snprintf(tp2, sizeof tp2, "  TP2 %.4g", tp[2]);
      std::fprintf(stderr, "           topology: B0 %zu  B1 %zu%s  TP0 %.4g  TP1 %.4g%s\n", betti[0], betti[1],
                   D == 3 ? ("  B2 " + std::to_string(betti[2])).c_str() : "", tp[0], tp[1], tp2);
    } else if (cfg.topology) {
      std::fprintf(stderr, "           topology: n/a (%s)\n", topo.error.c_str());
    }
    if (const int sig = pending_stop_signal()) throw Stopped{sig};
  }
  } catch (const Stopped& s) {
    log.end(status, std::string("stopped by ") + signal_name(s.signal) + " (signal " + std::to_string(s.signal) +
                        ") during: " + status.phase);
    die_of(s.signal);
  } catch (const std::exception& e) {
    log.end(status, std::string("failed: ") + e.what());
    throw;
  }
  if (!any) {
    std::fprintf(stderr, "the checkpoint in %s is already complete; nothing to do\n", cfg.out_dir.c_str());
    log.end(status, "finished (the checkpoint was already complete)");
    return 0;
  }
  log.end(status, "finished");
  // A run that refined its jamming jump (--refine-step) keeps the sub-stages
  // beside stages.csv too, as an ensemble keeps its realizations' (run-rr/refine.csv).
  if (cfg.refine_step > 0 && proto.refinement().watched) {
    const std::string text = dem::refinement_csv(proto.refinement());
    forcenet::io::write_file_atomically(out / "refine.csv", [&](std::ostream& o) { o << text; });
  }
  // The summary of the last snapshot, on stdout.
  std::printf("%s: %dD, %zu particles, rho = %.4f, Z = %.3f, <F> = %.6g (m_bar d_ave / tau_c^2), wall pressure %.6g\n",
              (out / (stage_name(r.stage) + ".contacts")).string().c_str(), D, r.network.particle_count(), r.rho,
              r.mean_contact_number, r.mean_force, r.pressure);
  if (topo.ok) {
    const auto& t = topo.result;
    std::printf("  topology (%s backend, forces / mean): %zu rattlers removed, %zu contacts, %zu wall contacts\n",
                t.backend.c_str(), t.rattlers_removed, t.contacts, t.wall_contacts);
    std::printf("  Betti numbers at threshold 0:");
    for (std::size_t k = 0; k < t.diagrams.size(); ++k)
      std::printf("%s B%zu = %zu", k ? "," : "", k, ft::betti_number(t.diagrams[k], 0.0));
    std::printf("\n  points (finite + essential):");
    for (std::size_t k = 0; k < t.diagrams.size(); ++k)
      std::printf("%s H%zu %zu + %zu", k ? "," : "", k, t.diagrams[k].pairs.size(), t.diagrams[k].essential.size());
    std::printf("\n  total persistence:");
    for (std::size_t k = 0; k < t.diagrams.size(); ++k)
      std::printf("%s TP%zu = %.6g", k ? "," : "", k, ft::total_persistence(t.diagrams[k]));
    const auto bins = ft::persistence_bins(t.diagram(0));
    std::printf("\n  B0 bins: rough %zu, weak %zu, medium %zu, strong %zu\n", bins.rough, bins.weak, bins.medium,
                bins.strong);
  } else if (cfg.topology) {
    std::printf("  topology: n/a (%s)\n", topo.error.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"compress-demo: the paper's compression protocol with forcenet's built-in DEM"};
  // The build id is what run.txt records as `build = ` (scripts/build-id.sh reads it here).
  app.set_version_flag("--version", std::string("compress-demo (forcenet) ") + forcenet::kVersion + ", build " +
                                        compress_demo::build_id());
  Config cfg;
  compress_demo::EnsembleConfig ens;
  app.add_option("--preset", cfg.preset, "System: 2d-hertz, 2d-linear or 3d-hertz")
      ->check(CLI::IsMember({"2d-hertz", "2d-linear", "3d-hertz"}))
      ->capture_default_str();
  app.add_option("--size", cfg.size,
                 "small (500 particles, nominal box 25x25 / 10^3 d_ave) or paper (2000 / 4000, 50x50 / 20^3); "
                 "the start box may be wider to fit the initial grid")
      ->check(CLI::IsMember({"small", "paper"}))
      ->capture_default_str();
  app.add_option("--seed", cfg.seed, "Seed of the initial sizes, sites and velocities (ensemble: of realization 1)")
      ->capture_default_str();
  auto* out_opt = app.add_option("--out-dir", cfg.out_dir,
                                 "Directory for snapshots, stages.csv and the checkpoint (ensemble: "
                                 "default ensemble-<preset>-<size>)")
                      ->capture_default_str();
  app.add_flag("--resume", cfg.resume, "Continue the run in --out-dir from its last completed stage");
  app.add_option("--integrator", cfg.integrator, "verlet (default) or gear")->check(CLI::IsMember({"verlet", "gear"}));
  app.add_option("--dt", cfg.dt, "Time step in tau_c (default: the paper's, 0.02 in 2D, 0.005 in 3D)");
  app.add_option("--threads", cfg.threads,
                 "Threads stepping one simulation (default 1; the trajectory is the same bits for every count)")
      ->check(CLI::Range(1u, forcenet::dem::kMaxThreads));
  app.add_option("--restitution", cfg.restitution, "Coefficient of restitution gamma_n is calibrated to")->capture_default_str();
  app.add_option("--mu", cfg.mu, "Friction coefficient (0: no friction, no rotation)")->capture_default_str();
  app.add_option("--relax-window", cfg.relax_window, "Steps per kinetic-energy window (default 1.5e5 paper, 2e4 small)");
  app.add_option("--rho-max", cfg.rho_max, "Final packing fraction (default: 0.906, 0.890, 0.710 as in the paper)");
  app.add_option("--damping-limit", cfg.damping_limit, "Cap on damping coefficient * inverse mass * dt per contact (default 0.2; 0 or off: no cap; docs/dem.md)")
      ->transform(CLI::Validator([](std::string& v) {
                               if (v == "off") v = "0";
                               char* end = nullptr;
                               const double x = std::strtod(v.c_str(), &end);
                               return (end != v.c_str() && *end == '\0' && x >= 0) ? std::string() : std::string("must be a number >= 0 or off");
                             },
                             "NUMBER >= 0"));
  // The sensitivity knobs (docs/dem.md, "Sensitivity options"); each default is the preset's choice.
  app.add_option("--zero-force-rule", cfg.rule,
                 "Reading of F_n = 0 in Eq. 1: attractive (default: the net force is clipped at 0) or literal "
                 "(0 whenever |damping| > |elastic|, during loading too)")
      ->check(CLI::IsMember({"attractive", "literal"}));
  app.add_option("--tangential-damping", cfg.tangential_damping,
                 "gamma_t / gamma_n (default 1: gamma_t = gamma_n; 0: no tangential damping)")
      ->check(CLI::Range(0.0, 1e6));
  std::string wall_friction = "on";
  app.add_option("--wall-friction", wall_friction, "on (default: walls have the particles' friction) or off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--wall-speed-factor", cfg.wall_speed_factor, "Wall speed in units of the preset's v0")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  app.add_option("--start", cfg.start,
                 "grid (default: the paper's square/cubic grid) or random (random sequential addition in the same "
                 "box, so the same rho0)")
      ->check(CLI::IsMember({"grid", "random"}));
  // The readings of the contact law (docs/dem.md, "Readings of the contact law").
  app.add_option("--spring-at-cap", cfg.spring_at_cap,
                 "Tangential spring when the Coulomb cap acts: rescale (default: by the factor that caps the force), "
                 "none (the force is capped, the spring kept: the paper read literally) or lammps (the spring alone "
                 "carries the capped force less the damping, as LAMMPS's gran/hertz/history)")
      ->check(CLI::IsMember({"rescale", "none", "lammps"}));
  app.add_option("--slip-velocity", cfg.slip_velocity,
                 "Tangential relative velocity at contacts and walls: full (default: of the contact points, with "
                 "the spins' term) or translational (v_i - v_j only; rotation still follows the torques)")
      ->check(CLI::IsMember({"full", "translational"}));
  app.add_option("--wall-material", cfg.wall_material,
                 "Wall contact law: particle (default: the particles' own law) or plexiglass (the paper's walls: "
                 "k_n of a particle on a flat PMMA wall, 2^(1+beta) the pair's, gamma_n calibrated to e on the wall)")
      ->check(CLI::IsMember({"particle", "plexiglass"}));
  app.add_option("--mean-force-cap", cfg.mean_force_cap, "Also stop once <F> exceeds this (simulation units)");
  compress_demo::add_refine_option(app, cfg);
  bool no_topology = false, no_figures = false;
  double progress_seconds = 10;
  // Plain flags: the negated form ("!--no-topology") shows as --no-topology{false} in the help.
  app.add_flag("--no-topology", no_topology, "Skip the persistence summary of the snapshots (stages.csv leaves B0..TP2 empty: not computed)");
  app.add_flag("--vtk", cfg.vtk,
               "Also write each stage as OUT/stage-NNN.vtp and the series as OUT/stages.pvd, time = rho "
               "(ParaView; docs/visualization.md)");
  app.add_option("--stop-after", cfg.stop_after, "Stop after this many stages, as an interruption would (for testing --resume)");
  app.add_flag("--refine-only", cfg.refine_only,
               "With --resume and --refine-step: a run the DEM stopped in a stage gets the refinement of its jamming "
               "jump from its checkpoint (OUT/refine.csv); its stages stay as they are");
  app.add_option("--progress-every", progress_seconds,
                 "Seconds between rewrites of OUT/progress.txt, where the run is and why it ended (docs/dem.md)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  // Ensembles (docs/ensembles.md).
  app.add_option("--realizations", ens.realizations, "Ensemble: run R realizations (seeds S0 .. S0+R-1) in OUT/run-rr")
      ->check(CLI::Range(std::size_t{1}, std::size_t{999}))
      ->capture_default_str();
  app.add_option("--jobs", ens.jobs, "Ensemble: realizations run in parallel (worker processes; threads for --analyze)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}))
      ->capture_default_str();
  app.add_flag("--analyze", ens.analyze, "Ensemble: then compute OUT/tables/*.csv and the figures");
  app.add_option("--thresholds", ens.thresholds, "Ensemble: the F_th grid LO:HI:STEP of thresholds.csv")
      ->capture_default_str();
  app.add_option("--mean-force-max", ens.mean_force_max,
                 "Ensemble: stages whose mean <F> exceeds this many newtons get in_range = 0");
  app.add_flag("--no-figures", no_figures, "Ensemble: write the tables but draw no figures");
  app.add_flag("--keep-stopped", ens.keep_stopped,
               "Ensemble: a realization the DEM stopped in a stage (an overload or a blow-up, which a rerun repeats) is "
               "not run again; --analyze uses the stages it completed and lists it in OUT/tables/stopped.csv (without "
               "it such a realization is retried and no tables are written)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "compress-demo: %s (see --help)\n", e.what());
    return 2;
  }
  cfg.topology = !no_topology;
  cfg.wall_friction = wall_friction == "on";
  ens.figures = !no_figures;
  ens.active = ens.realizations > 1 || ens.analyze;
  ens.out_dir_given = out_opt->count() > 0;
  if (!ens.active) {
    for (const char* opt : {"--jobs", "--thresholds", "--mean-force-max", "--no-figures", "--keep-stopped"})
      if (app.get_option(opt)->count() > 0) {
        std::fprintf(stderr, "compress-demo: %s is an ensemble option: add --realizations R (R > 1) or --analyze\n", opt);
        return 2;
      }
  }
  try {
    if (ens.active) {
      const int rc = compress_demo::run_ensemble(cfg, ens, argc, argv);
      if (rc == 0) forcenet::io::check_standard_output();
      return rc;
    }
    compress_demo::catch_stop_signals();
    // A single run refines only when asked (an ensemble passes its workers the step).
    if (cfg.refine_step < 0) cfg.refine_step = 0;
    if (cfg.refine_only && (!cfg.resume || !(cfg.refine_step > 0))) {
      std::fprintf(stderr, "compress-demo: --refine-only needs --resume and --refine-step S (S > 0)\n");
      return 2;
    }
    const compress_demo::Setup setup = compress_demo::make_setup(cfg, cfg.seed);
    const dem::Preset& preset = setup.preset;
    const dem::SimulationOptions& so = setup.sim;
    const auto banner = [&] {
      std::fprintf(stderr, "compress-demo %s (%s), seed %llu\n%s", preset.name.c_str(), preset.size.c_str(),
                   static_cast<unsigned long long>(cfg.seed), setup.units.describe().c_str());
      std::fprintf(stderr,
                   "  e = %.3g (calibrated at impact speed v0, zero-force rule '%s'): gamma_n = %.6g, k_t = %.6g, "
                   "gamma_t = %.6g, mu = %.3g\n",
                   preset.model.restitution, dem::rule_name(so.model.rule).c_str(), so.model.gamma_n, so.model.k_t,
                   so.model.gamma_t, so.model.mu);
      if (so.model.spring_at_cap != dem::SpringAtCap::Rescale || so.model.slip != dem::SlipVelocity::Full)
        std::fprintf(stderr, "  readings: spring at the Coulomb cap '%s', slip velocity '%s'\n",
                     dem::spring_at_cap_name(so.model.spring_at_cap).c_str(),
                     dem::slip_velocity_name(so.model.slip).c_str());
      if (so.wall_model)
        std::fprintf(stderr, "  walls (%s): k_n = %.6g, gamma_n = %.6g, k_t = %.6g, gamma_t = %.6g\n",
                     cfg.wall_material.c_str(), so.wall_model->k_n, so.wall_model->gamma_n, so.wall_model->k_t,
                     so.wall_model->gamma_t);
    };
    const int rc = preset.dim == 2 ? run<2>(cfg, preset, so, banner, progress_seconds)
                                   : run<3>(cfg, preset, so, banner, progress_seconds);
    if (rc == 0) forcenet::io::check_standard_output();
    return rc;
  } catch (const forcenet::InputError& e) {
    std::fprintf(stderr, "compress-demo: %s\n", e.what());
    return 2;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "compress-demo: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compress-demo: internal error: %s\n", e.what());
    return 1;
  }
}
