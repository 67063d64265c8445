// read_bench: how fast forcenet's readers turn a file into ContactNetworks,
// in MB/s of input (issue 15 item 1: >= 300 MB/s). Each FILE is read whole
// --reps times with the reader its kind names; the median time is printed
// with the rate, and a checksum of what was read (particles, contacts) so
// that a reader that skipped work would show.
//
//   read_bench [--reps R] contacts:FILE lammps:FILE[,ATOMS] fstat:FILE ...
//
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), as stage_bench
// measures, so that a loaded machine's waits do not count; the file is in the
// page cache after the first repetition, which is what "memory speed" means.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench_timing.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/lammps.hpp"
#include "forcenet/io/mercury.hpp"

namespace fs = std::filesystem;

namespace {

struct Count {
  std::size_t snapshots = 0, particles = 0, contacts = 0;
  void add(const forcenet::topology::ContactNetwork& n) {
    ++snapshots;
    particles += n.particle_count();
    contacts += n.contact_count() + n.wall_contact_count();
  }
};

Count read_once(const std::string& kind, const std::string& spec) {
  Count c;
  if (kind == "contacts") {
    c.add(forcenet::io::read_contact_file(spec));
  } else if (kind == "lammps") {
    const auto comma = spec.find(',');
    forcenet::io::LammpsInput in{spec.substr(0, comma), std::nullopt};
    if (comma != std::string::npos) in.atoms = spec.substr(comma + 1);
    forcenet::io::LammpsDumpSource source({in});
    while (auto s = source.next()) c.add(s->network);
  } else if (kind == "fstat") {
    forcenet::io::FstatSource source(spec);
    while (auto s = source.next()) c.add(s->network);
  } else {
    throw forcenet::InputError("unknown kind '" + kind + "' (contacts, lammps, fstat)");
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 7;
  std::vector<std::string> inputs;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--reps" && k + 1 < argc) reps = std::max(1, std::atoi(argv[++k]));
    else inputs.push_back(a);
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: read_bench [--reps R] KIND:FILE ... (KIND contacts, lammps, fstat)\n");
    return 2;
  }
  try {
    std::printf("%-8s %-40s %9s %10s %9s %12s %10s\n", "reader", "file", "MB", "median ms", "MB/s", "contacts",
                "snapshots");
    for (const auto& input : inputs) {
      const auto colon = input.find(':');
      if (colon == std::string::npos) throw forcenet::InputError(input + ": expected KIND:FILE");
      const std::string kind = input.substr(0, colon), spec = input.substr(colon + 1);
      double bytes = 0;
      std::string files = spec;
      for (std::size_t b = 0;;) {
        const auto e = files.find(',', b);
        bytes += static_cast<double>(fs::file_size(files.substr(b, e == std::string::npos ? e : e - b)));
        if (e == std::string::npos) break;
        b = e + 1;
      }
      Count count;
      const double median = forcenet::bench::median_of(
          forcenet::bench::time_runs(reps, forcenet::bench::CpuClock::Thread, [&] { count = read_once(kind, spec); }));
      const std::string shown = fs::path(spec.substr(0, spec.find(','))).filename().string();
      std::printf("%-8s %-40s %9.2f %10.2f %9.1f %12zu %10zu\n", kind.c_str(), shown.c_str(), bytes / 1e6, median,
                  bytes / 1e6 / (median / 1e3), count.contacts, count.snapshots);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "read_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
