// The run's own record of where it is: OUT/progress.txt, rewritten
// (atomically) every few seconds while the run goes on and once more when it
// ends, with the reason. A run killed without a chance to write (SIGKILL,
// the kernel's OOM killer) leaves "state = running" with the last stage, step
// and time it reached, and its pid for dmesg (docs/dem.md, "Why a run ended").
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace compress_demo {

struct RunStatus {
  std::size_t stage = 0;  // the stage under way (or the last one, once ended)
  double target_rho = 0;
  std::string phase;      // "compressing", "relaxing, window 3", "snapshot and topology", ...
  std::uint64_t step = 0;
  double rho = 0;
  std::optional<double> steps_per_second, seconds_left;
};

// The phase a progress record names: in a main stage "compressing" or
// "relaxing, window W"; while the refinement of rho_J runs its copies, the
// same after "refining rho_J, sub-stage J: " (its target_rho and rho are then
// the copy's, its stage the bracket's upper one).
inline std::string progress_phase(std::size_t sub_stage, bool relaxing, std::uint32_t window) {
  const std::string what = relaxing ? "relaxing, window " + std::to_string(window) : std::string("compressing");
  return sub_stage == 0 ? what : "refining rho_J, sub-stage " + std::to_string(sub_stage) + ": " + what;
}

class RunLog {
public:
  // Writes the first record at once. interval: seconds between rewrites.
  RunLog(std::filesystem::path file, double interval);

  // Rewrites the file if `interval` has passed since the last time (or force).
  void update(const RunStatus& status, bool force = false);
  // The last record: state is why the run ended ("finished", "stopped by SIGTERM", ...).
  void end(const RunStatus& status, const std::string& state);

  double elapsed() const;

private:
  void write(const RunStatus& status, const std::string& state);

  std::filesystem::path file_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  std::string started_;
};

// Signals that end a run (SIGHUP, SIGTERM, SIGINT): the handler says so on
// stderr at once and remembers the signal; the run notices it at its next
// progress report or stage end, records it in progress.txt, and then dies of
// the signal as it would have. A second signal kills at once.
void catch_stop_signals();
int pending_stop_signal();          // 0: none
[[noreturn]] void die_of(int signal);
const char* signal_name(int signal);

}  // namespace compress_demo
