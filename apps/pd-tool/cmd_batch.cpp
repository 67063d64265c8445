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
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace {

namespace fs = std::filesystem;

// The inputs, held compactly: a std::filesystem::path of "dir/snap-17.contacts"
// keeps a heap block per component, about 1.8 kB per input over the copies
// this command used to make, so that peak memory grew with the number of
// files (3.8x from 10^2 to 10^4 files; issue 12). Here an input costs its
// name's bytes and two integers: directory prefixes are kept once, names
// back to back in one string.
class InputList {
public:
  std::size_t size() const noexcept { return end_.size(); }
  // The path as the user would spell it: the directory argument joined with
  // the entry's name (what directory_iterator gives), or the argument itself.
  std::string path(std::size_t k) const { return prefixes_[prefix_[k]] + std::string(name(k)); }

  void add_file(const std::string& path) { add(path, prefix_id("")); }
  // A directory's *.contacts and *.contacts.gz files, sorted by name (the
  // order of a sort of their paths, which share the directory).
  void add_directory(const std::string& arg) {
    std::string names;
    std::vector<std::uint32_t> ends;
    for (const auto& entry : fs::directory_iterator(arg))
      if (entry.is_regular_file() && forcenet::io::without_gz(entry.path()).extension() == ".contacts") {
        names += entry.path().filename().string();
        ends.push_back(static_cast<std::uint32_t>(names.size()));
      }
    if (ends.empty()) throw forcenet::InputError(arg + ": no *.contacts (or *.contacts.gz) file in this directory");
    const auto at = [&](std::uint32_t k) {
      const std::uint32_t b = k ? ends[k - 1] : 0;
      return std::string_view(names).substr(b, ends[k] - b);
    };
    std::vector<std::uint32_t> order(ends.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return at(a) < at(b); });
    const std::uint32_t prefix = prefix_id((fs::path(arg) / "").string());
    for (const auto k : order) add(at(k), prefix);
  }

  // The output's file name: the input's stem (after dropping ".gz") and `ext`.
  std::string output_name(std::size_t k, const char* ext) const {
    return forcenet::io::without_gz(fs::path(std::string(name(k)))).stem().string() + ext;
  }

private:
  std::string_view name(std::size_t k) const {
    const std::size_t b = k ? end_[k - 1] : 0;
    return std::string_view(names_).substr(b, end_[k] - b);
  }
  std::uint32_t prefix_id(const std::string& prefix) {
    for (std::size_t k = 0; k < prefixes_.size(); ++k)
      if (prefixes_[k] == prefix) return static_cast<std::uint32_t>(k);
    prefixes_.push_back(prefix);
    return static_cast<std::uint32_t>(prefixes_.size() - 1);
  }
  void add(std::string_view name, std::uint32_t prefix) {
    names_ += name;
    if (names_.size() > std::numeric_limits<std::uint32_t>::max()) throw forcenet::InputError("batch: too many inputs");
    end_.push_back(static_cast<std::uint32_t>(names_.size()));
    prefix_.push_back(prefix);
  }

  std::vector<std::string> prefixes_;
  std::string names_;
  std::vector<std::uint32_t> end_, prefix_;
};

// Files given directly are taken as they are; a directory contributes its
// *.contacts and *.contacts.gz files (not recursively), sorted so the order
// never depends on the file system.
InputList expand_inputs(const std::vector<std::string>& args) {
  InputList files;
  for (const auto& arg : args) {
    if (fs::is_directory(fs::path(arg))) files.add_directory(arg);
    else files.add_file(arg);
  }
  return files;
}

// Two inputs with one output name would write the same file: the first
// input (in order) whose name an earlier one already has, and that earlier
// one. Sorted hashes of the names keep this check's memory to 16 bytes an input.
void refuse_shared_outputs(const InputList& files, const char* ext) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(files.size());
  for (std::size_t k = 0; k < files.size(); ++k)
    keys[k] = {std::hash<std::string>{}(files.output_name(k, ext)), static_cast<std::uint32_t>(k)};
  std::sort(keys.begin(), keys.end());
  std::size_t worst = files.size(), first = 0;
  for (std::size_t g = 0; g < keys.size();) {
    std::size_t e = g + 1;
    while (e < keys.size() && keys[e].first == keys[g].first) ++e;
    // One hash, in input order: the first input that repeats an earlier
    // name (almost always the group's second; a collision of different
    // names makes the search go on).
    bool found = false;
    for (std::size_t b = g + 1; b < e && !found; ++b)
      for (std::size_t a = g; a < b && !found; ++a)
        if (files.output_name(keys[a].second, ext) == files.output_name(keys[b].second, ext)) {
          found = true;
          if (keys[b].second < worst) worst = keys[b].second, first = keys[a].second;
        }
    g = e;
  }
  if (worst < files.size())
    throw forcenet::InputError(files.path(worst) + " and " + files.path(first) + " would both write " +
                               files.output_name(worst, ext));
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
    refuse_shared_outputs(files, extension(format));
    std::error_code ec;
    fs::create_directories(state->out_dir, ec);
    if (ec) throw forcenet::Error(state->out_dir + ": cannot create directory: " + ec.message());

    // The failures only (most runs have none), sorted by input at the end so
    // the report is in input order.
    struct Failure {
      std::size_t input;
      std::string message;
      bool input_error;
    };
    std::vector<Failure> failures;
    std::mutex failures_mutex;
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
      options.file = files.path(i);
      std::string error;
      bool input_error = false;
      try {
        const auto result = run_persistence(options, &totals);
        totals.count_input();
        forcenet::io::write_file_atomically(
            fs::path(state->out_dir) / files.output_name(i, extension(format)),
            [&](std::ostream& out) { forcenet::io::write_diagrams(out, result, format); },
            state->sync_at_end ? forcenet::io::Durability::none : forcenet::io::default_durability());
      } catch (const forcenet::ParseError& e) {
        error = e.what();  // already FILE:LINE: problem
        input_error = true;
      } catch (const forcenet::InputError& e) {
        error = options.file + ": " + e.what();
        input_error = true;
      } catch (const std::exception& e) {
        error = options.file + ": " + e.what();
      }
      if (!error.empty()) {
        ++failed_so_far;
        std::lock_guard lock(failures_mutex);
        failures.push_back({i, std::move(error), input_error});
      }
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
      for (std::size_t i = 0; i < files.size(); ++i) written += !skipped[i];
      written -= failures.size();
      throw Interrupted(InterruptScope::signal(),
                        "batch: interrupted by " + signal_name(InterruptScope::signal()) + ": " + std::to_string(written) + " of " + std::to_string(files.size()) +
                            " outputs written, each complete; the others were not started");
    }
    std::sort(failures.begin(), failures.end(), [](const Failure& a, const Failure& b) { return a.input < b.input; });
    const std::size_t failed = failures.size();
    bool only_input_errors = true;
    for (const auto& f : failures) {
      only_input_errors = only_input_errors && f.input_error;
      std::fprintf(stderr, "%s\n", f.message.c_str());
    }
    if (failed == 0) return;
    const std::string summary =
        "batch: " + std::to_string(failed) + " of " + std::to_string(files.size()) + " files failed";
    if (only_input_errors) throw forcenet::InputError(summary);
    throw forcenet::Error(summary);
  });
}

}  // namespace pdtool
