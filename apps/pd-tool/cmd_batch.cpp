// pd-tool batch: persistence diagrams of many contact files at once, in
// parallel (TBB). Each file's diagrams go to OUT_DIR/<file stem>.<format>,
// written atomically; the bytes are those `pd-tool diagrams` writes for the
// same file and options, whatever the number of threads. A failed file does
// not stop the others: its error is reported as one "FILE:LINE: problem"
// line at the end, and the exit status is non-zero.
#include "common.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace {

namespace fs = std::filesystem;

// Files given directly are taken as they are; a directory contributes its
// *.contacts and *.contacts.gz files (not recursively), sorted so the order never depends on
// the file system.
std::vector<fs::path> expand_inputs(const std::vector<std::string>& args) {
  std::vector<fs::path> files;
  for (const auto& arg : args) {
    const fs::path p(arg);
    if (fs::is_directory(p)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(p))
        if (entry.is_regular_file() && forcenet::io::without_gz(entry.path()).extension() == ".contacts")
          found.push_back(entry.path());
      if (found.empty()) throw forcenet::InputError(arg + ": no *.contacts (or *.contacts.gz) file in this directory");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  return files;
}

const char* extension(forcenet::io::DiagramFormat format) {
  switch (format) {
    case forcenet::io::DiagramFormat::Json: return ".json";
    case forcenet::io::DiagramFormat::Csv: return ".csv";
    case forcenet::io::DiagramFormat::Gudhi: return ".txt";
  }
  return ".json";
}

}  // namespace

void add_batch_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::vector<std::string> inputs;
    std::string out_dir;
    std::string format = "json";
    int jobs = 0;
    bool sync_at_end = false;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("batch", "Persistence diagrams of many contact files, in parallel");
  // The options of `diagrams`, minus the single FILE and the single positions
  // file (each input finds its own companion); --timing sums the stages.
  add_network_options(*cmd, state->network);
  for (const char* name : {"FILE", "--positions"}) cmd->remove_option(cmd->get_option(name));
  cmd->add_option("FILES", state->inputs, "Contact files, or directories of *.contacts files")->required();
  cmd->add_option("-o,--out-dir", state->out_dir, "Directory for the outputs, one file per input (created if missing)")
      ->required();
  cmd->add_option("--format", state->format, "Output format")
      ->check(CLI::IsMember({"json", "csv", "gudhi"}))
      ->capture_default_str();
  add_jobs_option(*cmd, state->jobs, "Threads");
  cmd->add_flag("--sync-at-end", state->sync_at_end,
                "One sync of the output file system at the end instead of an fsync per output (about 2x faster "
                "on many small files; a power cut during the run can leave some outputs empty)");
  cmd->callback([state] {
    const auto format = forcenet::io::parse_diagram_format(state->format);
    (void)forcenet::topology::make_backend(state->network.backend);  // an unknown name fails before any work
    const auto files = expand_inputs(state->inputs);

    // Two inputs with one stem would write the same output: refuse up front.
    std::map<std::string, fs::path> by_output;
    std::vector<fs::path> outputs;
    for (const auto& f : files) {
      const std::string name = forcenet::io::without_gz(f).stem().string() + extension(format);
      const auto [it, fresh] = by_output.emplace(name, f);
      if (!fresh)
        throw forcenet::InputError(f.string() + " and " + it->second.string() + " would both write " + name);
      outputs.push_back(fs::path(state->out_dir) / name);
    }
    std::error_code ec;
    fs::create_directories(state->out_dir, ec);
    if (ec) throw forcenet::Error(state->out_dir + ": cannot create directory: " + ec.message());

    // Per-file outcome, kept by index so the report is in input order.
    std::vector<std::string> errors(files.size());
    std::vector<char> input_error(files.size(), 0);
    Progress progress(true);
    StageTotals totals;
    std::atomic<std::size_t> done{0}, failed_so_far{0};
    std::vector<char> skipped(files.size(), 0);
    InterruptScope interrupt;
    auto process = [&](std::size_t i) {
      if (InterruptScope::requested()) {
        skipped[i] = 1;
        return;
      }
      NetworkOptions options = state->network;
      options.file = files[i].string();
      try {
        const auto result = run_persistence(options, &totals);
        totals.count_input();
        forcenet::io::write_file_atomically(
            outputs[i], [&](std::ostream& out) { forcenet::io::write_diagrams(out, result, format); },
            state->sync_at_end ? forcenet::io::Durability::none : forcenet::io::default_durability());
      } catch (const forcenet::ParseError& e) {
        errors[i] = e.what();  // already FILE:LINE: problem
        input_error[i] = 1;
      } catch (const forcenet::InputError& e) {
        errors[i] = options.file + ": " + e.what();
        input_error[i] = 1;
      } catch (const std::exception& e) {
        errors[i] = options.file + ": " + e.what();
      }
      if (!errors[i].empty()) ++failed_so_far;
      progress.update("pd-tool batch: " + std::to_string(++done) + "/" + std::to_string(files.size()) + " files, " +
                      std::to_string(failed_so_far.load()) + " failed");
    };
    const int threads = thread_count(state->jobs);
    tbb::task_arena arena(threads);
    arena.execute([&] {
      // grain 1: files differ in size by orders of magnitude.
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, files.size(), 1), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) process(i);
      });
    });

    progress.finish();
    // Also after an interruption or failures: what was written is made durable.
    if (state->sync_at_end) forcenet::io::sync_file_system(state->out_dir);
    if (state->network.timing) totals.print("batch");
    if (InterruptScope::requested()) {
      std::size_t written = 0;
      for (std::size_t i = 0; i < files.size(); ++i) written += !skipped[i] && errors[i].empty();
      throw Interrupted(InterruptScope::signal(),
                        "batch: interrupted by " + signal_name(InterruptScope::signal()) + ": " + std::to_string(written) + " of " + std::to_string(files.size()) +
                            " outputs written, each complete; the others were not started");
    }
    std::size_t failed = 0;
    bool only_input_errors = true;
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (errors[i].empty()) continue;
      ++failed;
      only_input_errors = only_input_errors && input_error[i];
      std::fprintf(stderr, "%s\n", errors[i].c_str());
    }
    if (failed == 0) return;
    const std::string summary =
        "batch: " + std::to_string(failed) + " of " + std::to_string(files.size()) + " files failed";
    if (only_input_errors) throw forcenet::InputError(summary);
    throw forcenet::Error(summary);
  });
}

}  // namespace pdtool
