// The timing loop the benchmark programs share: a CPU clock (a thread's or the
// process's, so that on a shared machine the other sessions' load does not
// count as the method's time) and the times of repeated runs, summarised as
// their best or their median.
#pragma once

#include <time.h>

#include <algorithm>
#include <vector>

namespace forcenet::bench {

enum class CpuClock {
  Thread,   // CLOCK_THREAD_CPUTIME_ID: the calling thread only
  Process,  // CLOCK_PROCESS_CPUTIME_ID: every thread of the process
};

inline double cpu_ms(CpuClock clock) {
  timespec t{};
  clock_gettime(clock == CpuClock::Thread ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// Runs f() `reps` times (at least once); the CPU time of each run, in ms.
template <class F>
std::vector<double> time_runs(int reps, CpuClock clock, F&& f) {
  std::vector<double> ms;
  for (int r = 0; r < std::max(reps, 1); ++r) {
    const double t0 = cpu_ms(clock);
    f();
    ms.push_back(cpu_ms(clock) - t0);
  }
  return ms;
}

inline double best_of(const std::vector<double>& ms) { return *std::min_element(ms.begin(), ms.end()); }

// The upper median (the middle one of an odd count).
inline double median_of(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace forcenet::bench
