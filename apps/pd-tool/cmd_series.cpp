// pd-tool series: one CSV row of measures per snapshot of a run (a LAMMPS
// dump with many timesteps, a directory of contact files or per-timestep
// dumps, a MercuryDPM .fstat file, or one contact file). Snapshots are read
// one at a time, in order, and their persistence is computed in parallel (a
// TBB pipeline); rows are written in input order, so the bytes are the same
// whatever the number of threads.
#include "common.hpp"

#include "forcenet/frontend/tables.hpp"

#include <oneapi/tbb/parallel_pipeline.h>
#include <oneapi/tbb/task_arena.h>

#include <malloc.h>

#include <charconv>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

namespace {

// Every row has the columns of H0..H_top, top fixed by the first snapshot.
std::string row(std::size_t index, ft::Snapshot& s, const NetworkOptions& o, int top,
                const std::vector<double>& thresholds, StageTotals& totals) {
  StageTimer timer(o.timing, &totals);
  auto options = filtration_options(o);
  if (options.max_hom < 0) options.max_hom = top;
  // A file without a dimension follows the run's first snapshot when that was 3D.
  if (options.dim == 0 && s.network.dim() == 0 && top >= 2) options.dim = 3;
  else settle_dimension(s.network, o, s.label);
  const auto backend = ft::make_backend(o.backend);
  timer.lap("read");  // ~0: the input stage reads the snapshot and adds its own time
  const auto graph = ft::build_filtration(s.network, options);
  timer.lap("filtration");
  const auto r = ft::compute_persistence(graph, *backend);
  timer.lap("persistence");
  totals.count_input();
  return forcenet::frontend::series_row(index, s, r, thresholds);
}

struct Item {
  std::size_t index = 0;
  ft::Snapshot snapshot;
  std::string text;
  std::exception_ptr error;
};

}  // namespace

void add_series_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string thresholds;
    std::string output;
    int jobs = 0;
    bool quiet = false;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("series", "One CSV row of measures per snapshot of a run (LAMMPS dump, directory, .fstat)");
  add_network_options(*cmd, state->network);
  cmd->get_option("FILE")->description(
      "A LAMMPS dump local file, a MercuryDPM .fstat file, a directory of contact files or of per-timestep "
      "LAMMPS dumps, or one contact file");
  cmd->add_option("-t,--thresholds", state->thresholds,
                  "Betti numbers also at these thresholds: LO:HI:STEP (inclusive) or a list T1,T2,... (default: none)");
  add_output_option(*cmd, state->output);
  add_jobs_option(*cmd, state->jobs, "Threads");
  cmd->add_flag("-q,--quiet", state->quiet, "No progress line on stderr");
  cmd->callback([state] {
    // Every snapshot allocates and frees the same few megabytes; glibc would
    // hand them back to the kernel each time (brk, munmap) and the next
    // snapshot would fault them in again, which took more system time than
    // the native backend's own work at paper size. Keep them for reuse.
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    const auto& o = state->network;
    // Threshold 0 has its columns already (B<k>_at_0): a grid from 0 does not repeat them.
    auto thresholds = state->thresholds.empty() ? std::vector<double>{} : parse_thresholds(state->thresholds);
    std::erase(thresholds, 0.0);
    (void)ft::make_backend(o.backend);  // an unknown name fails before any reading
    auto source = open_source(o);
    // An .fstat run: its fn < 0 contacts and non-contact lines, summed over
    // the snapshots and noted once at the end (a note per snapshot would bury
    // the progress line of a long run).
    const auto* fstat = dynamic_cast<const forcenet::io::FstatSource*>(source.get());
    forcenet::io::FstatCounts fstat_total;
    std::size_t fstat_contacts = 0;
    auto count_fstat = [&](const std::optional<ft::Snapshot>& s) {
      if (!fstat || !s) return;
      const auto& c = fstat->counts();
      fstat_total.negative_normal += c.negative_normal;
      fstat_total.left_out_negative += c.left_out_negative;
      fstat_total.noncontact += c.noncontact;
      fstat_contacts += s->network.contact_count() + s->network.wall_contact_count() + c.left_out_negative;
    };
    // The first snapshot fixes the columns (H0..H_{dim-1} unless --max-hom says otherwise).
    std::optional<ft::Snapshot> first = source->next();
    count_fstat(first);
    if (first) settle_dimension(first->network, o, first->label);
    int top = o.max_hom;
    if (top < 0) {
      if (first) top = ft::resolve_dimensions(first->network, filtration_options(o)).second;
      else top = (o.dim == 3 ? 3 : 2) - 1;
    }
    const int threads = thread_count(state->jobs);
    Progress progress(!state->quiet);
    StageTotals totals;
    InterruptScope interrupt;
    write_output(state->output, [&](std::ostream& out) {
      out << forcenet::frontend::series_header(top, thresholds);
      std::size_t read = 0, written = 0;
      bool exhausted = false;
      auto input = [&](tbb::flow_control& fc) -> Item* {
        if (exhausted || InterruptScope::requested()) {
          fc.stop();
          return nullptr;
        }
        auto item = std::make_unique<Item>();
        item->index = read;
        try {
          const auto start = std::chrono::steady_clock::now();
          std::optional<ft::Snapshot> s;
          if (first) {
            s = std::move(first);
          } else {
            s = source->next();
            count_fstat(s);
          }
          totals.add(0, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
          first.reset();
          if (!s) {
            fc.stop();
            return nullptr;
          }
          item->snapshot = std::move(*s);
        } catch (...) {
          // Reported in order by the output stage; nothing after it is read.
          item->error = std::current_exception();
          exhausted = true;
        }
        ++read;
        return item.release();
      };
      auto compute = [&](Item* item) -> Item* {
        if (!item->error) {
          try {
            item->text = row(item->index, item->snapshot, o, top, thresholds, totals);
          } catch (...) {
            item->error = std::current_exception();
          }
          item->snapshot.network = ft::ContactNetwork{};  // free the network early
        }
        return item;
      };
      bool failed = false;
      std::exception_ptr first_error;
      auto output = [&](Item* item) {
        std::unique_ptr<Item> owned(item);
        if (failed) return;
        if (item->error) {
          failed = true;
          first_error = item->error;
          return;
        }
        out << item->text;
        progress.update("pd-tool series: " + std::to_string(++written) + " snapshots");
      };
      tbb::task_arena arena(threads);
      arena.execute([&] {
        tbb::parallel_pipeline(
            static_cast<std::size_t>(2 * threads),
            tbb::make_filter<void, Item*>(tbb::filter_mode::serial_in_order, input) &
                tbb::make_filter<Item*, Item*>(tbb::filter_mode::parallel, compute) &
                tbb::make_filter<Item*, void>(tbb::filter_mode::serial_in_order, output));
      });
      progress.finish();
      if (o.timing) totals.print("series");
      if (first_error) std::rethrow_exception(first_error);
      if (fstat && !InterruptScope::requested())
        note_fstat_counts(fstat_total, fstat_contacts,
                          forcenet::io::input_name(o.file) + " (" + std::to_string(written) + " snapshots)", o);
      // Thrown inside the writer: a file output is discarded with its temporary
      // (the old file, if any, stays); rows already on standard output stay.
      if (InterruptScope::requested())
        throw Interrupted(InterruptScope::signal(), "series: interrupted by " + signal_name(InterruptScope::signal()) +
                                                        " after " + std::to_string(written) + " snapshots; " +
                                                        (state->output.empty() || state->output == "-"
                                                             ? "the rows written so far are complete"
                                                             : state->output + " was not written"));
    });
  });
}

}  // namespace pdtool
