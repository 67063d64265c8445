// compress-demo's ensemble mode (docs/ensembles.md): R realizations in
// OUT/run-rr, run by worker processes (the program itself, as a single run)
// and spread over MPI ranks under mpirun; then the analysis of every stage
// snapshot into OUT/tables/*.csv and the figures.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "demo.hpp"
#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/ensemble/measures_file.hpp"
#include "forcenet/error.hpp"
#include "forcenet/frontend/thresholds.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/csv_table.hpp"
#include "forcenet/topology/measures.hpp"

#ifdef FORCENET_HAVE_MPI
#include <mpi.h>
#endif
#ifdef FORCENET_HAVE_FIGURES
#include "forcenet/figures/figures.hpp"
#endif

extern char** environ;

namespace compress_demo {

namespace fs = std::filesystem;
namespace ft = forcenet::topology;
namespace fe = forcenet::ensemble;
using Clock = std::chrono::steady_clock;

namespace {

// --- MPI -------------------------------------------------------------------

// mpirun (OpenMPI, PMIx, or the PMI of other launchers) sets one of these.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// The ranks of this command: rank 0 of 1 without mpirun.
class Ranks {
public:
  Ranks(int& argc, char**& argv) {
    if (!launched_by_mpirun()) return;
#ifdef FORCENET_HAVE_MPI
    MPI_Init(&argc, &argv);
    mpi_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
    (void)argc;
    (void)argv;
    throw forcenet::InputError(
        "launched by mpirun, but this build has no MPI support (rebuild with libopenmpi-dev installed and "
        "-DFORCENET_WITH_MPI=ON), or run without mpirun and use --jobs");
#endif
  }
  ~Ranks() {
#ifdef FORCENET_HAVE_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // The largest status over ranks (every rank calls it).
  int max(int status) const {
#ifdef FORCENET_HAVE_MPI
    if (mpi_) {
      int out = 0;
      MPI_Allreduce(&status, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return out;
    }
#endif
    return status;
  }
  // Rank 0's status, on every rank.
  int from_root(int status) const {
#ifdef FORCENET_HAVE_MPI
    if (mpi_) MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return status;
  }
  std::string who() const { return size_ > 1 ? "compress-demo (rank " + std::to_string(rank_) + ")" : "compress-demo"; }

private:
  bool mpi_ = false;
  int rank_ = 0, size_ = 1;
};

// --- parameters ------------------------------------------------------------

// --thresholds: the front-ends' one grammar, with the ensemble's rules
// (increasing, at most 10000: one row per threshold and stage).
std::vector<double> parse_thresholds(const std::string& text) {
  return forcenet::frontend::parse_thresholds(text, "--thresholds", forcenet::frontend::ensemble_threshold_rules());
}

std::string run_dir_name(std::size_t r, std::size_t realizations) {
  char buf[32];
  std::snprintf(buf, sizeof buf, realizations >= 100 ? "run-%03zu" : "run-%02zu", r);
  return buf;
}

// ensemble.txt: every parameter that decides the runs; a rerun must give the
// same text. The analysis options (thresholds, the <F> cap) are not in it: the
// same runs may be analysed again with others, and tables/analysis.txt
// records the ones the tables were made with.
std::string ensemble_text(const Config& cfg, const EnsembleConfig& ens, const Setup& first) {
  std::string print = fingerprint(first.preset, first.sim);
  // The seed line belongs to realization 1; the ensemble has a base seed instead.
  const auto at = print.find("seed = ");
  if (at != std::string::npos) print.erase(at, print.find('\n', at) + 1 - at);
  std::ostringstream o;
  o << "# compress-demo ensemble (docs/ensembles.md): a rerun must match every line\n"
    << "realizations = " << ens.realizations << "\n"
    << "base_seed = " << cfg.seed << "\n"
    << "topology = " << (cfg.topology ? "on" : "off") << "\n"
    << print;
  return o.str();
}

std::string first_difference(const std::string& there, const std::string& here) {
  std::istringstream a(there), b(here);
  std::string x, y;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, x)), gb = static_cast<bool>(std::getline(b, y));
    if (!ga && !gb) return "";
    if (!ga) x = "(nothing)";
    if (!gb) y = "(nothing)";
    if (x != y) return "'" + x + "' there, '" + y + "' here";
  }
}

// --- realizations ----------------------------------------------------------

// Stopped: the DEM stopped it part-way (an overload or a blow-up in a stage,
// which the same binary and seed repeat) and --keep-stopped keeps it as it is:
// it is not run again, and the analysis uses the stages it completed.
enum class State { Fresh, Resume, Complete, Stopped };

struct Realization {
  std::size_t index = 0;  // 1-based
  std::uint64_t seed = 0;
  fs::path dir;
  std::string print;  // expected run.txt
  State state = State::Fresh;
  std::size_t stages = 0;  // stages its checkpoint covers
  std::optional<dem::Refinement> refinement;  // a complete run's, when refinement is on
  std::string stop_reason;  // Stopped: the DEM's message, from run-rr/progress.txt
  // Kept without its snapshots and checkpoint (a banked realization,
  // docs/ensembles.md): run-rr/measures.json stands for its snapshots.
  bool banked = false;
  // The wall seconds of its last worker process, when that one was killed
  // without a record (note_unmeasured_workers), for cpu.txt; "-" when unknown.
  std::string unmeasured_wall = "-";
};

// run-rr/measures.json: the measures of a realization's snapshots, written by
// --analyze (and when a worker ends, with --analyze), read in their place.
fs::path measures_path(const fs::path& dir) { return dir / "measures.json"; }

// Why the DEM stopped a realization part-way, from the last state its
// progress.txt records ("failed: stage N (rho -> X): ..." or "failed:
// refinement sub-stage K below stage N (rho -> X): ...": an error raised in a
// stage's simulation, which the protocol prefixes with the stage), or "" for
// any other end (finished, a signal, an I/O error, no file).
std::string dem_stop_reason(const fs::path& dir) {
  const std::string state = last_state(dir);
  const std::string failed = "failed: ";
  if (state.rfind(failed, 0) != 0) return "";
  std::string reason = state.substr(failed.size());
  if (reason.rfind("stage ", 0) == 0 || reason.rfind("refinement sub-stage ", 0) == 0) return reason;
  return "";
}

// A banked realization (measures.json, no checkpoint.bin): Complete when its
// progress.txt says it finished, Resume with the stages of its stages.csv
// when the DEM stopped it (which --keep-stopped turns into Stopped); it can
// never be run again, as it has no checkpoint to run from.
void classify_banked(Realization& r) {
  r.banked = true;
  const fs::path stages = r.dir / "stages.csv";
  if (!fs::exists(stages))
    throw forcenet::InputError(r.dir.string() + ": a banked realization (measures.json, no checkpoint.bin) without its "
                               "stages.csv");
  r.stages = forcenet::io::read_csv_table(stages).row_count();
  const std::string state = last_state(r.dir);
  if (state.rfind("finished", 0) == 0)
    r.state = State::Complete;
  else if (!dem_stop_reason(r.dir).empty())
    r.state = State::Resume;
  else
    throw forcenet::InputError(r.dir.string() + ": a banked realization (measures.json, no checkpoint.bin) whose "
                               "progress.txt says '" + state + "': only one that finished or that the DEM stopped "
                               "can be kept without its checkpoint");
}

template <int D>
void classify(Realization& r, const Setup& s) {
  r.state = State::Fresh;
  r.stages = 0;
  r.stop_reason.clear();
  r.banked = false;
  const fs::path run_file = r.dir / "run.txt", checkpoint = r.dir / "checkpoint.bin";
  if (!fs::exists(run_file)) return;
  const std::string recorded = without_build_lines(read_text(run_file));
  if (!dem::fingerprint_matches(recorded, s.preset, s.sim))
    throw forcenet::InputError(run_file.string() + ": this realization was made with other parameters (" +
                               first_difference(recorded, r.print) + "); use another --out-dir");
  if (!fs::exists(checkpoint)) {
    // A banked realization has no checkpoint: its measures file and
    // progress.txt say what it is. Anything else never finished a stage and
    // starts over.
    if (fs::exists(measures_path(r.dir))) classify_banked(r);
    return;
  }
  r.state = State::Resume;               // a checkpoint that does not load: the worker says why
  try {
    const dem::Packing packing = dem::make_packing(s.preset.packing);
    dem::CompressionProtocol<D> proto(s.sim, packing, s.preset.protocol);
    std::ifstream in(checkpoint, std::ios::binary);
    proto.load(in);
    r.stages = proto.stage();
    if (proto.done()) r.state = State::Complete;
    if (proto.done() && s.preset.protocol.refine_step > 0) r.refinement = proto.refinement();
  } catch (const forcenet::Error&) {
  }
}

// Builds the protocol once, so what the DEM rejects (a bad time step, ...)
// is reported before anything is written.
template <int D>
void check_protocol(const Setup& s) {
  const dem::Packing packing = dem::make_packing(s.preset.packing);
  dem::CompressionProtocol<D> proto(s.sim, packing, s.preset.protocol);
  (void)proto;
}

// keep_stopped (--keep-stopped): an unfinished realization that the DEM
// stopped (dem_stop_reason) is Stopped, with the stages its checkpoint has.
void classify(Realization& r, const Setup& s, bool keep_stopped) {
  r.refinement.reset();
  if (s.preset.dim == 2)
    classify<2>(r, s);
  else
    classify<3>(r, s);
  if (keep_stopped && r.state == State::Resume && r.stages > 0) {
    r.stop_reason = dem_stop_reason(r.dir);
    if (!r.stop_reason.empty()) r.state = State::Stopped;
  }
}

// run-rr/refine.csv of a complete realization: the refinement its checkpoint
// carries (the worker, a plain single run, keeps it there). Not written for a
// run whose stages were made before refinement was on: it has no bracket.
void record_refinement(const Realization& r) {
  if (r.state != State::Complete || !r.refinement || !r.refinement->watched) return;
  const std::string text = dem::refinement_csv(*r.refinement);
  const fs::path file = r.dir / "refine.csv";
  if (fs::exists(file) && read_text(file) == text) return;
  forcenet::io::write_file_atomically(file, [&](std::ostream& o) { o << text; });
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.empty() ? "(its log is empty)" : last;
}

// The environment of a worker: ours without the launcher's variables, so a
// worker never mistakes itself for an MPI rank.
std::vector<std::string> worker_environment() {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string v(*e);
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0) continue;
    env.push_back(v);
  }
  return env;
}

struct Worker {
  pid_t pid = -1;
  Realization* r = nullptr;
  Clock::time_point start;
};

pid_t spawn_worker(const std::string& exe, const std::vector<std::string>& args, const Realization& r) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string summary = (r.dir / "summary.txt").string(), log = (r.dir / "log.txt").string();
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, summary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  std::vector<std::string> all{exe};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"--seed", std::to_string(r.seed), "--out-dir", r.dir.string()});
  if (r.state == State::Resume) all.push_back("--resume");
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  auto envs = worker_environment();
  std::vector<char*> envp;
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw forcenet::Error("cannot start a worker (" + exe + "): " + std::strerror(rc));
  return pid;
}

// A signal that asks the ensemble to stop (SIGINT, SIGTERM, SIGHUP, and
// SIGPIPE when whatever read our progress lines went away): the
// parent passes it on to its workers and waits for them, so no worker is
// left running on its own; their checkpoints make a rerun resume.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

class StopSignals {
public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t k = 0; k < kCount; ++k) sigaction(kSignals[k], &sa, &old_[k]);
  }
  ~StopSignals() {
    for (std::size_t k = 0; k < kCount; ++k) sigaction(kSignals[k], &old_[k], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

private:
  static constexpr std::size_t kCount = 4;
  static constexpr int kSignals[kCount] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
  struct sigaction old_[kCount] {};
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// --- the CPU time of each worker process -----------------------------------

// OUT/run-rr/cpu.txt, or nothing when the record is absent or unreadable (it
// is a record, not an input of any result: repro-report is the one that
// refuses a bad line).
std::optional<forcenet::ensemble::RealizationCpu> cpu_record(const fs::path& dir) {
  try {
    return forcenet::ensemble::read_realization_cpu(dir / "cpu.txt");
  } catch (const forcenet::InputError&) {
    return std::nullopt;
  }
}

// The worker processes that have run the realization: each one's log starts
// with its banner ("compress-demo PRESET (SIZE), seed S", main.cpp), appended
// to run-rr/log.txt.
std::size_t logged_processes(const fs::path& dir) {
  std::ifstream in(dir / "log.txt");
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("compress-demo ", 0) == 0 && line.find("), seed ") != std::string::npos) ++n;
  return n;
}

// cpu.txt lines for N processes that ran unmeasured, the last with WALL.
std::string unmeasured_lines(std::size_t n, const std::string& wall) {
  std::string text;
  for (std::size_t k = 0; k < n; ++k) text += "- " + (k + 1 == n ? wall : std::string("-")) + " unmeasured\n";
  return text;
}

// A worker process killed together with its parent (SIGKILL: a session's end,
// the OOM killer) writes no line to cpu.txt, so the record would sum less than
// the realization cost. Before this command starts any worker: the processes
// log.txt names beyond the record's lines get "- WALL unmeasured" lines (WALL:
// the last one's wall seconds, from its progress.txt, when that is still its
// report, i.e. says running), now where cpu.txt exists, else when the next
// worker ends (record_cpu). Readers count such a realization's CPU as unknown.
void note_unmeasured_workers(Realization& r) {
  r.unmeasured_wall = "-";
  if (last_state(r.dir) == "running") {
    std::ifstream in(r.dir / "progress.txt");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("elapsed_seconds = ", 0) == 0) {
        char* end = nullptr;
        const double wall = std::strtod(line.c_str() + 18, &end);
        if (end != line.c_str() + 18 && std::isfinite(wall) && wall >= 0) {
          char text[32];
          std::snprintf(text, sizeof text, "%.2f", wall);
          r.unmeasured_wall = text;
        }
      }
  }
  const fs::path file = r.dir / "cpu.txt";
  if (!fs::exists(file)) return;
  const auto record = cpu_record(r.dir);
  if (!record) return;  // unreadable: left as it is, for repro-report to refuse
  const std::size_t logged = logged_processes(r.dir);
  if (logged <= record->processes) return;
  std::string text = read_text(file);
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += unmeasured_lines(logged - record->processes, r.unmeasured_wall);
  forcenet::io::write_file_atomically(file, [&](std::ostream& o) { o << text; });
  r.unmeasured_wall = "-";
}

// Appends one line to OUT/run-rr/cpu.txt for a worker process that ended:
// its user + system CPU seconds (from wait4), its wall seconds and how it
// ended. A realization continued by later commands gets one line per process;
// one killed together with its parent gets "- WALL unmeasured" from the next
// command (note_unmeasured_workers, or here, before this process's line, when
// the realization had no cpu.txt yet).
void record_cpu(Realization& r, double cpu, double wall, const char* how) {
  std::size_t lines = 0;
  if (fs::exists(r.dir / "cpu.txt")) {
    const auto record = cpu_record(r.dir);
    lines = record ? record->processes : 0;
  }
  // This process's banner is in log.txt too.
  const std::size_t logged = logged_processes(r.dir);
  const std::size_t missing = logged > lines + 1 ? logged - lines - 1 : 0;
  append_cpu_line(r.dir, unmeasured_lines(missing, r.unmeasured_wall), cpu, wall, how);
  r.unmeasured_wall = "-";
}

// The progress line's "(X CPU[ in N processes])" from that record.
std::string cpu_phrase(const fs::path& dir) {
  const auto record = cpu_record(dir);
  if (!record) return "";
  const double cpu = record->cpu_seconds;
  const std::size_t n = record->processes;
  std::string s = " (" + format_seconds(cpu) + " CPU";
  if (n > 1) s += " in " + std::to_string(n) + " processes";
  if (!record->whole()) s += ", " + std::to_string(record->unmeasured) + " of them not measured";
  return s + ")";
}

void cache_measures(const Realization& r, const EnsembleConfig& ens, const Setup& first);

// Runs the realizations that are not complete, `jobs` at a time. Returns the
// number that failed; stopped counts those that ended early (--stop-after).
std::size_t run_workers(std::vector<Realization*>& todo, const Config& cfg, const EnsembleConfig& ens,
                        const Setup& first, const Ranks& ranks, std::size_t& stopped) {
  std::string exe;
  std::error_code ec;
  exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || exe.empty()) throw forcenet::Error("cannot find the program's own executable (/proc/self/exe)");
  auto args = single_run_arguments(cfg);
  if (cfg.refine_step >= 0) args.insert(args.end(), {"--refine-step", exact(cfg.refine_step)});
  const auto t0 = Clock::now();
  std::vector<Worker> running;
  std::size_t next = 0, finished = 0, failed = 0;
  stopped = 0;
  const StopSignals signals;
  g_stop_signal = 0;
  while (next < todo.size() || !running.empty()) {
    if (g_stop_signal != 0) {
      const int sig = g_stop_signal;
      for (const auto& w : running) ::kill(w.pid, SIGTERM);
      for (const auto& w : running) {
        int status = 0;
        rusage ru{};
        if (::wait4(w.pid, &status, 0, &ru) > 0) record_cpu(*w.r, cpu_seconds(ru), seconds_since(w.start), "interrupted");
      }
      throw forcenet::Error("interrupted by signal " + std::to_string(sig) + " (" + strsignal(sig) + "); " +
                            std::to_string(running.size()) +
                            " realizations were stopped and keep their checkpoints: rerun the same command to resume");
    }
    while (next < todo.size() && running.size() < ens.jobs) {
      Realization* r = todo[next++];
      try {
        fs::create_directories(r->dir, ec);
        if (ec) throw forcenet::Error(r->dir.string() + ": cannot create the directory: " + ec.message());
        running.push_back({spawn_worker(exe, args, *r), r, Clock::now()});
      } catch (const forcenet::Error& e) {
        // The workers already running finish; this one counts as failed.
        ++finished;
        ++failed;
        std::fprintf(stderr, "%s: realization %zu (%s) could not be started: %s\n", ranks.who().c_str(), r->index,
                     r->dir.string().c_str(), e.what());
      }
    }
    bool reaped = false;
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      rusage ru{};
      const pid_t p = ::wait4(running[k].pid, &status, WNOHANG, &ru);
      if (p == 0) {
        ++k;
        continue;
      }
      reaped = true;
      Worker w = running[k];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      Realization& r = *w.r;
      ++finished;
      const double took = seconds_since(w.start), elapsed = seconds_since(t0);
      const std::size_t left = todo.size() - finished;
      const std::string eta = left == 0 ? "done" : format_seconds(elapsed / static_cast<double>(finished) * static_cast<double>(left));
      const bool ok = p > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (!ok) {
        if (p > 0) record_cpu(r, cpu_seconds(ru), took, "failed");
        // A worker that the DEM stopped in a stage (its progress.txt says
        // so) keeps the measures of the stages it completed, whatever the
        // options (so that it can be banked); with --keep-stopped it leaves
        // a Stopped realization, not a failure.
        bool by_dem = false;
        if (p > 0 && WIFEXITED(status)) {
          classify(r, first.preset.packing.seed == r.seed ? first : make_setup(cfg, r.seed), true);
          by_dem = r.state == State::Stopped;
          if (by_dem) cache_measures(r, ens, first);
        }
        if (ens.keep_stopped && by_dem) {
          std::fprintf(stderr, "%s: [%zu/%zu] %s (seed %llu) was stopped by the DEM after %zu stage%s (%s), kept "
                               "(--keep-stopped): %s\n",
                       ranks.who().c_str(), finished, todo.size(), r.dir.filename().string().c_str(),
                       static_cast<unsigned long long>(r.seed), r.stages, r.stages == 1 ? "" : "s",
                       format_seconds(took).c_str(), r.stop_reason.c_str());
          continue;
        }
        ++failed;
        std::string how = p < 0                ? std::string("could not be waited for")
                          : WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                : "failed with exit code " + std::to_string(WEXITSTATUS(status));
        std::fprintf(stderr, "%s: realization %zu (%s) %s after %s: %s\n", ranks.who().c_str(), r.index,
                     r.dir.string().c_str(), how.c_str(), format_seconds(took).c_str(),
                     last_line(r.dir / "log.txt").c_str());
        continue;
      }
      classify(r, first.preset.packing.seed == r.seed ? first : make_setup(cfg, r.seed), false);
      record_refinement(r);
      record_cpu(r, cpu_seconds(ru), took, r.state == State::Complete ? "complete" : "stopped");
      if (r.state != State::Complete) {
        ++stopped;
        std::fprintf(stderr, "%s: [%zu/%zu] %s (seed %llu) stopped after stage %zu of an unfinished run (%s)\n",
                     ranks.who().c_str(), finished, todo.size(), r.dir.filename().string().c_str(),
                     static_cast<unsigned long long>(r.seed), r.stages, format_seconds(took).c_str());
        continue;
      }
      cache_measures(r, ens, first);
      std::fprintf(stderr, "%s: [%zu/%zu] %s (seed %llu) done in %s%s; elapsed %s, ETA %s\n", ranks.who().c_str(),
                   finished, todo.size(), r.dir.filename().string().c_str(), static_cast<unsigned long long>(r.seed),
                   format_seconds(took).c_str(), cpu_phrase(r.dir).c_str(), format_seconds(elapsed).c_str(), eta.c_str());
    }
    if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return failed;
}

// --- analysis --------------------------------------------------------------

// A stage snapshot. Before the first contact, compress-demo writes a contact
// file with comments only, which the reader refuses: such a network is its
// particles alone.
ft::ContactNetwork read_snapshot(const fs::path& contacts, const fs::path& positions) {
  std::ifstream in(contacts);
  if (!in) throw forcenet::InputError(contacts.string() + ": cannot open");
  bool any = false;
  for (std::string line; !any && std::getline(in, line);) {
    const auto at = line.find_first_not_of(" \t\r");
    any = at != std::string::npos && line[at] != '#';
  }
  if (any) return forcenet::io::read_contact_file(contacts, positions);
  std::ifstream pos(positions);
  if (!pos) throw forcenet::InputError(positions.string() + ": cannot open");
  return forcenet::io::read_positions(pos, positions.string());
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct SnapshotTask {
  std::size_t realization = 0;
  fs::path contacts, positions;
  int stage = 0;  // table stage: the snapshot's stage index + 1
  double rho = 0, target_rho = 0, pressure = 0, dem_seconds = 0;
};

std::vector<SnapshotTask> snapshot_tasks(const std::vector<const Realization*>& these) {
  std::vector<SnapshotTask> tasks;
  for (const Realization* rp : these) {
    const Realization& r = *rp;
    const auto table = forcenet::io::read_csv_table(r.dir / "stages.csv");
    if (table.row_count() < r.stages)
      throw forcenet::InputError((r.dir / "stages.csv").string() + ": " + std::to_string(table.row_count()) +
                                 " rows, but the checkpoint has " + std::to_string(r.stages) + " stages");
    for (std::size_t row = 0; row < r.stages; ++row) {
      SnapshotTask t;
      t.realization = r.index;
      const double stage = table.required(row, "stage");
      if (stage != static_cast<double>(row))
        throw forcenet::InputError((r.dir / "stages.csv").string() + ": row " + std::to_string(row + 1) +
                                   " is not stage " + std::to_string(row));
      t.stage = static_cast<int>(row) + 1;
      t.rho = table.required(row, "rho");
      t.target_rho = table.required(row, "target_rho");
      t.pressure = table.required(row, "pressure");
      t.dem_seconds = table.required(row, "wall_seconds");
      t.contacts = r.dir / (stage_name(row) + ".contacts");
      t.positions = r.dir / (stage_name(row) + ".positions");
      tasks.push_back(std::move(t));
    }
  }
  return tasks;
}

// Measures every snapshot, `jobs` threads; results in task order, whatever the thread count.
std::vector<fe::SnapshotMeasures> measure_all(const std::vector<SnapshotTask>& tasks, const fe::MeasureOptions& mo,
                                              double force_unit, std::size_t jobs) {
  std::vector<fe::SnapshotMeasures> out(tasks.size());
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < tasks.size();) {
      try {
        const double c0 = thread_cpu_seconds();
        const SnapshotTask& t = tasks[k];
        const auto net = read_snapshot(t.contacts, t.positions);
        fe::SnapshotMeasures m = fe::measure_snapshot(net, mo);
        m.realization = static_cast<int>(t.realization);
        m.stage = t.stage;
        m.rho = t.rho;
        m.target_rho = t.target_rho;
        m.pressure = t.pressure;
        m.force_unit_si = force_unit;
        m.seconds = t.dem_seconds + (thread_cpu_seconds() - c0);
        out[k] = std::move(m);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const std::size_t n = std::max<std::size_t>(1, std::min(jobs, tasks.size()));
  std::vector<std::thread> threads;
  for (std::size_t k = 1; k < n; ++k) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

fe::MeasureOptions measure_options(const EnsembleConfig& ens, const Setup& first) {
  fe::MeasureOptions mo;
  mo.thresholds = parse_thresholds(ens.thresholds);
  mo.filtration.dim = first.preset.dim;
  return mo;
}

// The stages (1-based) of an ensemble's first realization whose H0 diagrams
// its measures file keeps: the example diagram of tables/diagram_example.csv
// is that realization's first stage at or past rho_J (its last stage when
// rho_J is not found), so the file keeps the stages around the realization's
// own steepest rise of Z_all (one below to three above its lower end) and its
// last. Every other snapshot's diagram is left out: it is most of the bytes.
std::vector<int> h0_stages(std::span<const fe::SnapshotMeasures> own) {
  std::vector<int> keep;
  if (own.empty()) return keep;
  std::size_t lo = 0;
  double steepest = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < own.size(); ++k) {
    const double d = own[k + 1].rho - own[k].rho;
    const double slope = d > 0 ? (own[k + 1].z_all - own[k].z_all) / d : -std::numeric_limits<double>::infinity();
    if (slope > steepest) {
      steepest = slope;
      lo = k;
    }
  }
  for (std::size_t k = lo == 0 ? 0 : lo - 1; k <= lo + 3 && k < own.size(); ++k) keep.push_back(own[k].stage);
  if (keep.empty() || keep.back() != own.back().stage) keep.push_back(own.back().stage);
  return keep;
}

// Writes run-rr/measures.json for realization r from its snapshots' measures
// (in stage order).
void write_measures(const Realization& r, std::span<const fe::SnapshotMeasures> own, const fe::MeasureOptions& mo) {
  const std::vector<int> h0 = r.index == 1 ? h0_stages(own) : std::vector<int>{};
  const std::string text = fe::measures_json(own, mo, [&](const fe::SnapshotMeasures& m) {
    return std::find(h0.begin(), h0.end(), m.stage) != h0.end();
  });
  forcenet::io::write_file_atomically(measures_path(r.dir), [&](std::ostream& o) { o << text; });
}

// Realization r's measures from its measures.json, when that file is there
// and was made under these options; nothing otherwise (its snapshots are
// measured then). A banked realization has no snapshots: its file must read.
std::optional<fe::MeasuresFile> cached_measures(const Realization& r, const fe::MeasureOptions& mo) {
  const fs::path file = measures_path(r.dir);
  if (!fs::exists(file)) return std::nullopt;
  try {
    fe::MeasuresFile f = fe::read_measures_json(file, mo);
    if (f.snapshots.size() != r.stages)
      throw forcenet::InputError(file.string() + ": " + std::to_string(f.snapshots.size()) +
                                 " snapshots, but the realization has " + std::to_string(r.stages) + " stages");
    for (std::size_t k = 0; k < f.snapshots.size(); ++k)
      if (f.snapshots[k].realization != static_cast<int>(r.index) || f.snapshots[k].stage != static_cast<int>(k) + 1)
        throw forcenet::InputError(file.string() + ": snapshot " + std::to_string(k + 1) + " is not stage " +
                                   std::to_string(k + 1) + " of realization " + std::to_string(r.index));
    return f;
  } catch (const forcenet::InputError& e) {
    if (r.banked) throw;
    std::fprintf(stderr, "compress-demo: %s; measuring its snapshots again\n", e.what());
    return std::nullopt;
  }
}

// With --analyze, a realization's measures are kept as soon as its worker
// ends (finished, or stopped by the DEM and kept), so that a long ensemble
// can be banked realization by realization (docs/ensembles.md). A failure
// here is reported and left to the analysis, which measures again.
void cache_measures(const Realization& r, const EnsembleConfig& ens, const Setup& first) {
  if (!ens.analyze || (r.state != State::Complete && r.state != State::Stopped)) return;
  try {
    const auto mo = measure_options(ens, first);
    if (cached_measures(r, mo)) return;
    const auto own = measure_all(snapshot_tasks({&r}), mo, first.units.force, 1);
    write_measures(r, own, mo);
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "compress-demo: %s: its measures were not kept (the analysis measures it again): %s\n",
                 r.dir.string().c_str(), e.what());
  }
}

// tables/stopped.csv: one row per realization the DEM stopped (State::Stopped):
// its index and seed, the stages it completed and the rho of the last, the
// stage it stopped in and that stage's target (from the DEM's message), and
// the cause: overload (a contact squeezed past the overlap limit with the
// packing at rest), blow-up (the limits with the packing in motion) or error.
forcenet::io::CsvTable stopped_table(const std::vector<Realization>& all) {
  forcenet::io::CsvTable t({"realization", "seed", "stages", "rho", "stopped_stage", "stopped_target_rho", "cause"});
  for (const auto& r : all) {
    if (r.state != State::Stopped) continue;
    const auto stages = forcenet::io::read_csv_table(r.dir / "stages.csv");
    const double rho = stages.required(r.stages - 1, "rho");
    // "stage N (rho -> X): ..." or "refinement sub-stage K below stage N (rho -> X): ...".
    const std::string& why = r.stop_reason;
    const std::string head = why.substr(0, why.find("): ") + 1);  // up to the target's ')'
    std::string stage, target;
    if (auto at = head.rfind("stage "); at != std::string::npos) {  // the main stage, after any "sub-stage K"
      at += 6;
      stage = head.substr(at, head.find_first_not_of("0123456789", at) - at);
    }
    if (auto at = head.find("(rho -> "); at != std::string::npos) {
      at += 8;
      target = head.substr(at, head.find(')', at) - at);
    }
    const char* cause = why.find("was squeezed") != std::string::npos ? "overload"
                        : why.find("blew up") != std::string::npos  ? "blow-up"
                                                                    : "error";
    t.add_row({std::to_string(r.index), std::to_string(r.seed), std::to_string(r.stages), forcenet::io::csv_number(rho),
               stage, target, cause});
  }
  return t;
}

std::string opt(const std::optional<double>& v, const char* fmt = "%.4f") {
  if (!v) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

int analyze(const Config& cfg, const EnsembleConfig& ens, const Setup& first, std::vector<Realization>& all,
            const fs::path& out, Clock::time_point t0) {
  const fe::MeasureOptions mo = measure_options(ens, first);
  // Each realization's measures: from its measures.json when that holds, else
  // from its snapshots (and then kept in measures.json).
  std::vector<std::vector<fe::SnapshotMeasures>> per(all.size());
  std::vector<std::vector<bool>> per_h0(all.size());
  std::vector<const Realization*> to_measure;
  std::vector<std::size_t> to_measure_at;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (auto f = cached_measures(all[k], mo)) {
      per[k] = std::move(f->snapshots);
      per_h0[k] = std::move(f->has_h0);
    } else {
      to_measure.push_back(&all[k]);
      to_measure_at.push_back(k);
    }
  }
  const auto tasks = snapshot_tasks(to_measure);
  const std::size_t cached = all.size() - to_measure.size();
  const std::size_t threads = std::min(ens.jobs, std::max<std::size_t>(1, tasks.size()));
  std::fprintf(stderr, "compress-demo: analysing %zu snapshots%s%s\n", tasks.size(),
               to_measure.empty() ? ""
                                  : (" of " + std::to_string(to_measure.size()) + " realization" +
                                     (to_measure.size() == 1 ? "" : "s") + " (" +
                                     std::to_string(threads) + (threads == 1 ? " thread)" : " threads)"))
                                        .c_str(),
               cached == 0 ? ""
                           : ("; the measures of " + std::to_string(cached) + " realization" + (cached == 1 ? "" : "s") +
                              " from their measures.json")
                                 .c_str());
  {
    const auto measured = measure_all(tasks, mo, first.units.force, ens.jobs);
    std::size_t at = 0;
    for (std::size_t j = 0; j < to_measure.size(); ++j) {
      const Realization& r = *to_measure[j];
      auto& own = per[to_measure_at[j]];
      own.assign(measured.begin() + static_cast<std::ptrdiff_t>(at),
                 measured.begin() + static_cast<std::ptrdiff_t>(at + r.stages));
      at += r.stages;
      per_h0[to_measure_at[j]].assign(r.stages, true);
      write_measures(r, own, mo);
    }
  }
  std::vector<fe::SnapshotMeasures> measures;
  for (auto& own : per) std::move(own.begin(), own.end(), std::back_inserter(measures));
  fe::EnsembleOptions eo;
  eo.mean_force_cap_si = ens.mean_force_max;
  eo.preset = cfg.preset;
  eo.law = dem::law_name(first.preset.law);
  eo.wall_seconds = seconds_since(t0);
  const fe::EnsembleResult result = fe::aggregate_ensemble(measures, eo);
  // The example diagram's snapshot must be one whose H0 diagram is at hand.
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (static_cast<int>(all[k].index) != result.transitions.example_realization) continue;
    const int stage = result.transitions.example_stage;
    if (stage >= 1 && static_cast<std::size_t>(stage) <= per_h0[k].size() && !per_h0[k][static_cast<std::size_t>(stage) - 1])
      throw forcenet::InputError(measures_path(all[k].dir).string() + ": the example diagram is stage " +
                                 std::to_string(stage) + " of this realization, whose H0 diagram the file does not "
                                 "keep (it keeps the stages around its own jump and its last)");
  }
  const auto tables = fe::ensemble_tables(result);
  fe::write_ensemble_tables(tables, out / "tables");
  forcenet::io::write_file_atomically(out / "tables" / "analysis.txt", [&](std::ostream& o) {
    o << "# the analysis options these tables were made with (docs/ensembles.md)\n"
      << "build = " << build_id() << "\n"
      << "realizations = " << ens.realizations << "\n"
      << "thresholds = " << ens.thresholds << "\n"
      << "mean_force_max = " << (ens.mean_force_max ? exact(*ens.mean_force_max) : std::string("none")) << "\n";
  });

  // The realizations the DEM stopped (--keep-stopped) and the stages they have:
  // tables/stopped.csv; the stage tables' `realizations` column counts the rest.
  const auto kept = stopped_table(all);
  if (kept.row_count() > 0) {
    forcenet::io::write_file_atomically(out / "tables" / "stopped.csv", [&](std::ostream& o) { kept.write(o); });
  } else {
    std::error_code ec;
    fs::remove(out / "tables" / "stopped.csv", ec);  // an older analysis's
  }

  // rho_J refined: every realization's run-rr/refine.csv, when there is one.
  std::vector<fe::RealizationRefinement> refined;
  for (const auto& r : all)
    if (fs::exists(r.dir / "refine.csv"))
      refined.push_back(fe::read_realization_refinement(r.dir / "refine.csv", static_cast<int>(r.index)));
  if (!refined.empty()) {
    const auto table = fe::refinement_table(refined);
    forcenet::io::write_file_atomically(out / "tables" / "refine.csv", [&](std::ostream& o) { table.write(o); });
  } else {
    std::error_code ec;
    fs::remove(out / "tables" / "refine.csv", ec);  // an older analysis's
  }

  const auto& x = result.transitions;
  std::printf("%s: %s (%s), %zu realizations of %zu particles, %zu stages\n", out.string().c_str(), cfg.preset.c_str(),
              cfg.size.c_str(), x.realizations, x.particles, x.stages);
  if (x.rho_j)
    std::printf("  rho_J = %.4f (steepest rise of Z_all = 2C/N between stage means)\n", *x.rho_j);
  else
    std::printf("  rho_J: n/a (%s)\n", x.jamming_note.c_str());
  if (x.jamming)
    std::printf("  tanh fit of Z_all: centre %.4f, width %.4f, rms %.3g%s\n", x.jamming->rho_j, x.jamming->width,
                x.jamming->rms_residual, x.jamming->bracketed ? "" : ", NOT bracketed");
  if (!refined.empty()) {
    const auto f = fe::summarize_refinement(refined);
    if (f.refined > f.unresolved)
      std::printf("  rho_J refined (probes to %s inside each realization's steepest stage pair, within [%s, %s]): %s "
                  "+- %s (sd %s over %zu of %zu realizations%s)\n",
                  opt(f.step, "%.4g").c_str(), opt(f.bracket_lo).c_str(), opt(f.bracket_hi).c_str(),
                  opt(f.rho_j.mean).c_str(), opt(f.rho_j.se).c_str(), opt(f.rho_j_sd).c_str(),
                  f.refined - f.unresolved, f.realizations,
                  f.unresolved ? ("; " + std::to_string(f.unresolved) + " not narrowed").c_str() : "");
    else
      std::printf("  rho_J refined: none of the %zu realizations has a refined bracket\n", f.realizations);
    if (f.refined > 0)
      std::printf("  steps of %s one after the other (a finer protocol): %zu of %zu jammed within a stage spacing "
                  "past the bracket, rho_J %s +- %s%s\n",
                  opt(f.step, "%.4g").c_str(), f.fine_jammed, f.refined, opt(f.fine_rho_j.mean).c_str(),
                  opt(f.fine_rho_j.se).c_str(),
                  f.fine_unjammed_max ? (", the others unjammed up to rho = " + opt(f.fine_unjammed_max)).c_str() : "");
  }
  for (std::size_t k = 0; k < kept.row_count(); ++k)
    std::printf("  stopped by the DEM (kept, --keep-stopped): realization %s (seed %s) after stage %d (rho = %s), in "
                "stage %s (rho -> %s): %s (its run-rr/progress.txt); the stages after it have fewer realizations\n",
                kept.text(k, "realization").c_str(), kept.text(k, "seed").c_str(),
                static_cast<int>(kept.required(k, "stages")) - 1, opt(kept.number(k, "rho")).c_str(),
                kept.text(k, "stopped_stage").c_str(), kept.text(k, "stopped_target_rho").c_str(),
                kept.text(k, "cause").c_str());
  std::printf("  rho_p = %s (first stage where >= half percolate at F_th = 0), %s (from then on)\n",
              opt(x.rho_p_first).c_str(), opt(x.rho_p_stable).c_str());
  std::printf("  at rho_J: Z = %s, phi_c = %s; first jammed stage (rho = %s): Z = %s, phi_c = %s\n",
              opt(x.z_at_rho_j, "%.3f").c_str(), opt(x.phi_c_at_rho_j, "%.3f").c_str(), opt(x.rho_jammed).c_str(),
              opt(x.z_jammed, "%.3f").c_str(), opt(x.phi_c_jammed, "%.3f").c_str());
  std::printf("  rho_max = %s, max <F> = %s N%s\n", opt(x.rho_max).c_str(), opt(x.mean_force_max_si, "%.4g").c_str(),
              x.mean_force_cap_si ? (", cap " + opt(x.mean_force_cap_si, "%.4g") + " N: shown up to rho = " +
                                     opt(x.rho_shown_max))
                                        .c_str()
                                  : "");
  // The stages' own DEM time leaves out a realization's refinement and its
  // start; the workers' CPU (run-rr/cpu.txt) has all of it, where recorded
  // for every process of the realization.
  double worker_cpu = 0;
  std::size_t with_cpu = 0;
  for (const auto& r : all) {
    const auto record = cpu_record(r.dir);
    if (!record || !record->whole()) continue;
    worker_cpu += record->cpu_seconds;
    ++with_cpu;
  }
  std::string workers;
  if (with_cpu > 0)
    workers = "; the worker processes " + format_seconds(worker_cpu) + " CPU, refinement included (run-rr/cpu.txt" +
              (with_cpu < all.size() ? ", " + std::to_string(with_cpu) + " of " + std::to_string(all.size()) +
                                           " realizations"
                                     : std::string()) +
              ")";
  std::printf("  time: %s (the stages' DEM + analysis, summed over realizations%s), this command %s wall\n",
              format_seconds(x.cpu_seconds).c_str(), workers.c_str(), format_seconds(seconds_since(t0)).c_str());
  std::printf("  tables: %s\n", (out / "tables").string().c_str());
  std::fflush(stdout);

  if (!ens.figures) return 0;
#ifdef FORCENET_HAVE_FIGURES
  try {
    forcenet::figures::FigureOptions fo;
    fo.title = cfg.preset + " (" + cfg.size + "), " + std::to_string(x.realizations) + " realizations";
    fo.preset = cfg.preset;
    const auto figs = forcenet::figures::render_ensemble_figures(out, fo);
    std::printf("  figures: %zu files in %s\n", figs.size(), (out / "figures").string().c_str());
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "compress-demo: the tables are written, but the figures failed: %s\n", e.what());
    return 1;
  }
#else
  std::printf("  figures: not drawn (this build has no apps/figures)\n");
#endif
  return 0;
}

// --- the command -----------------------------------------------------------

int ensemble_main(const Config& cfg_in, const EnsembleConfig& ens, const Ranks& ranks) {
  const auto t0 = Clock::now();
  Config cfg = cfg_in;
  if (!ens.out_dir_given) cfg.out_dir = "ensemble-" + cfg.preset + "-" + cfg.size;
  const fs::path out(cfg.out_dir);
  // Everything is checked before anything is written.
  parse_thresholds(ens.thresholds);
  if (ens.mean_force_max && !(*ens.mean_force_max > 0 && std::isfinite(*ens.mean_force_max)))
    throw forcenet::InputError("--mean-force-max must be a positive number of newtons");
  if (cfg.seed > std::numeric_limits<std::uint64_t>::max() - ens.realizations)
    throw forcenet::InputError("--seed is too large for this many realizations");
  const Setup first = make_setup(cfg, cfg.seed);
  // An ensemble refines by default with the preset's step, and passes it to its workers.
  if (cfg.refine_step < 0) cfg.refine_step = first.preset.protocol.refine_step;
  if (first.preset.dim == 2)
    check_protocol<2>(first);
  else
    check_protocol<3>(first);
  std::vector<Realization> all(ens.realizations);
  for (std::size_t k = 0; k < all.size(); ++k) {
    Realization& r = all[k];
    r.index = k + 1;
    r.seed = cfg.seed + k;
    r.dir = out / run_dir_name(r.index, ens.realizations);
    const Setup s = k == 0 ? first : make_setup(cfg, r.seed);
    r.print = fingerprint(s.preset, s.sim);
  }

  // ensemble.txt, by rank 0; every rank learns whether it matched.
  int status = 0;
  if (ranks.rank() == 0) {
    try {
      const std::string text = ensemble_text(cfg, ens, first);
      const fs::path file = out / "ensemble.txt";
      {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec) throw forcenet::InputError(out.string() + ": cannot create the directory: " + ec.message());
      }
      // Rank 0 holds the ensemble's lock for the whole command; each worker
      // holds its realization's (run-rr/.lock) while it runs.
      hold_directory_lock(out, "an ensemble");
      if (fs::exists(file)) {
        const std::string there = read_text(file);
        if (!dem::fingerprint_matches(there, text, first.preset, first.sim))
          throw forcenet::InputError(file.string() + ": this ensemble was made with other parameters (" +
                                     first_difference(there, text) + "); use another --out-dir");
      } else {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec) throw forcenet::InputError(out.string() + ": cannot create the directory: " + ec.message());
        forcenet::io::write_file_atomically(file, [&](std::ostream& o) { o << text; });
      }
    } catch (const forcenet::InputError& e) {
      std::fprintf(stderr, "compress-demo: %s\n", e.what());
      status = 2;
    }
  }
  status = ranks.from_root(status);
  if (status != 0) {
    if (ranks.rank() != 0) std::fprintf(stderr, "%s: stopping: rank 0 refused the ensemble\n", ranks.who().c_str());
    return status;
  }

  // This rank's realizations: r with (r - 1) mod K == k.
  std::size_t failed = 0, stopped = 0;
  try {
    std::vector<Realization*> mine, todo;
    for (auto& r : all)
      if ((r.index - 1) % static_cast<std::size_t>(ranks.size()) == static_cast<std::size_t>(ranks.rank()))
        mine.push_back(&r);
    std::size_t complete = 0, resume = 0, kept = 0, banked_stopped = 0;
    for (auto* r : mine) {
      classify(*r, r->index == 1 ? first : make_setup(cfg, r->seed), ens.keep_stopped);
      record_refinement(*r);
      note_unmeasured_workers(*r);
      if (r->state == State::Complete)
        ++complete;
      else if (r->state == State::Stopped)
        ++kept;
      else if (r->banked) {
        // The DEM stopped it, and without a checkpoint it cannot run again:
        // a failure of this command, as the stop itself was.
        ++banked_stopped;
        std::fprintf(stderr, "%s: realization %zu (%s) is a banked realization that the DEM stopped (measures.json, no "
                             "checkpoint.bin): it is not run again (%s)\n",
                     ranks.who().c_str(), r->index, r->dir.string().c_str(), dem_stop_reason(r->dir).c_str());
      } else {
        if (r->state == State::Resume) ++resume;
        todo.push_back(r);
      }
    }
    const std::string kept_phrase =
        kept ? ", " + std::to_string(kept) + " stopped by the DEM (kept: --keep-stopped)" : std::string();
    std::fprintf(stderr, "%s: %zu realization%s in %s: %zu complete (skipped)%s, %zu to resume, %zu to start; %zu at a time\n",
                 ranks.who().c_str(), mine.size(), mine.size() == 1 ? "" : "s", out.string().c_str(), complete,
                 kept_phrase.c_str(), resume, todo.size() - resume,
                 std::min(ens.jobs, std::max<std::size_t>(todo.size(), 1)));
    if (!todo.empty()) failed = run_workers(todo, cfg, ens, first, ranks, stopped);
    failed += banked_stopped;
    if (failed) {
      bool by_dem = banked_stopped > 0;
      for (const auto* r : todo) by_dem = by_dem || (r->state != State::Complete && !dem_stop_reason(r->dir).empty());
      std::fprintf(stderr, "%s: %zu of %zu realizations failed (their logs: OUT/run-rr/log.txt); the others are kept; "
                           "rerun the same command to retry (remove a realization's directory to start it afresh)%s\n",
                   ranks.who().c_str(), failed, mine.size(),
                   by_dem && !ens.keep_stopped
                       ? "; a realization the DEM stopped in a stage stops there again: add --keep-stopped to analyse "
                         "the stages it completed"
                       : "");
      status = 1;
    }
  } catch (const forcenet::InputError& e) {
    std::fprintf(stderr, "%s: %s\n", ranks.who().c_str(), e.what());
    status = 2;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "%s: %s\n", ranks.who().c_str(), e.what());
    status = 1;
  }
  const int worst = ranks.max(status);
  if (worst != 0) {
    if (status == 0) std::fprintf(stderr, "%s: stopping: another rank failed\n", ranks.who().c_str());
    return worst;
  }
  const int stopped_any = ranks.max(stopped > 0 ? 1 : 0);
  if (stopped_any) {
    if (ranks.rank() == 0)
      std::fprintf(stderr, "compress-demo: some realizations stopped early (--stop-after); rerun without it to finish "
                           "them%s\n",
                   ens.analyze ? " and analyse" : "");
    return 0;
  }
  if (!ens.analyze) {
    if (ranks.rank() == 0)
      std::fprintf(stderr, "compress-demo: all %zu realizations complete in %s (%s); add --analyze for the tables\n",
                   all.size(), out.string().c_str(), format_seconds(seconds_since(t0)).c_str());
    return 0;
  }

  // Rank 0 analyses every realization.
  status = 0;
  if (ranks.rank() == 0) {
    try {
      for (auto& r : all) {
        classify(r, r.index == 1 ? first : make_setup(cfg, r.seed), ens.keep_stopped);
        record_refinement(r);
        if (r.state != State::Complete && r.state != State::Stopped)
          throw forcenet::InputError(r.dir.string() + ": realization " + std::to_string(r.index) +
                                     " is not complete (on a filesystem every rank shares?)");
      }
      status = analyze(cfg, ens, first, all, out, t0);
    } catch (const forcenet::InputError& e) {
      std::fprintf(stderr, "compress-demo: %s\n", e.what());
      status = 2;
    } catch (const forcenet::Error& e) {
      std::fprintf(stderr, "compress-demo: %s\n", e.what());
      status = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "compress-demo: internal error: %s\n", e.what());
      status = 1;
    }
  }
  status = ranks.from_root(status);
  if (status != 0 && ranks.rank() != 0)
    std::fprintf(stderr, "%s: stopping: the analysis on rank 0 failed\n", ranks.who().c_str());
  return status;
}

}  // namespace

void add_refine_option(CLI::App& app, Config& cfg) {
  app.add_option("--refine-step", cfg.refine_step,
                 "Refine each realization's jamming jump with measurement-only sub-stages of this step in packing "
                 "fraction, from the state at the lower end of its steepest rise of Z (default: an ensemble the preset's, "
                 "0.0025; a single run 0, off); the main stages are unchanged; the sub-stages are in the checkpoint and in "
                 "OUT/refine.csv (an ensemble: OUT/run-rr/refine.csv)")
      ->check(CLI::Range(0.0, 1.0));
}

int run_ensemble(const Config& cfg, const EnsembleConfig& ens, int argc, char** argv) {
  Ranks ranks(argc, argv);
  return ensemble_main(cfg, ens, ranks);
}

}  // namespace compress_demo
