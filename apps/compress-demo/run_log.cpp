#include "run_log.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <ostream>

#include "forcenet/io/atomic_file.hpp"

namespace compress_demo {

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

long max_rss_kb() {
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? u.ru_maxrss : -1;  // kilobytes on Linux
}

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_single_run_stop_signal(int sig) {
  // Only async-signal-safe calls here.
  const char* name = sig == SIGHUP ? "SIGHUP" : sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "a signal";
  const char head[] = "\ncompress-demo: stopped by ";
  const char tail[] = "; the stages written so far are complete, continue with --resume\n";
  (void)!write(2, head, sizeof head - 1);
  (void)!write(2, name, std::strlen(name));
  (void)!write(2, tail, sizeof tail - 1);
  g_stop = sig;
  std::signal(sig, SIG_DFL);
}

}  // namespace

RunLog::RunLog(std::filesystem::path file, double interval)
    : file_(std::move(file)), interval_(interval), start_(std::chrono::steady_clock::now()), last_(start_),
      started_(utc_now()) {
  write(RunStatus{}, "starting");
}

double RunLog::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunLog::update(const RunStatus& status, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  write(status, "running");
}

void RunLog::end(const RunStatus& status, const std::string& state) { write(status, state); }

void RunLog::write(const RunStatus& s, const std::string& state) {
  last_ = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(last_ - start_).count();
  forcenet::io::write_file_atomically(file_, [&](std::ostream& o) {
    char buf[160];
    o << "# compress-demo progress: rewritten every " << interval_
      << " s while the run goes on and when it ends.\n"
         "# state = running with no such pid alive: the process was killed without warning\n"
         "# (SIGKILL or the OOM killer: see docs/dem.md, \"Why a run ended\").\n";
    o << "state = " << state << "\n";
    o << "pid = " << ::getpid() << "\n";
    o << "started = " << started_ << "\n";
    o << "updated = " << utc_now() << "\n";
    std::snprintf(buf, sizeof buf, "%.1f", elapsed);
    o << "elapsed_seconds = " << buf << "\n";
    o << "stage = " << s.stage << "\n";
    std::snprintf(buf, sizeof buf, "%.6g", s.target_rho);
    o << "target_rho = " << buf << "\n";
    o << "phase = " << s.phase << "\n";
    o << "step = " << s.step << "\n";
    std::snprintf(buf, sizeof buf, "%.6f", s.rho);
    o << "rho = " << buf << "\n";
    if (s.steps_per_second) {
      std::snprintf(buf, sizeof buf, "%.0f", *s.steps_per_second);
      o << "steps_per_second = " << buf << "\n";
    }
    if (s.seconds_left) {
      std::snprintf(buf, sizeof buf, "%.0f", *s.seconds_left);
      o << "seconds_left = " << buf << "\n";
    }
    o << "max_rss_kb = " << max_rss_kb() << "\n";
  });
}

void catch_stop_signals() {
  g_stop = 0;
  for (int sig : {SIGHUP, SIGTERM, SIGINT}) std::signal(sig, on_single_run_stop_signal);
}

int pending_stop_signal() { return g_stop; }

void die_of(int sig) {
  std::signal(sig, SIG_DFL);
  std::raise(sig);
  std::_Exit(128 + sig);  // not reached unless the signal is blocked
}

const char* signal_name(int sig) {
  return sig == SIGHUP ? "SIGHUP" : sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "a signal";
}

}  // namespace compress_demo
