// SIGKILL a program while it writes one of its outputs (issue 6, item 5).
// Every forcenet output goes to `.NAME.tmp.PID.N` beside NAME and is renamed
// over NAME when complete (io/atomic_file.hpp), so "mid-write" means: that
// temporary exists. The helpers start the program, watch its output
// directory, and kill it the moment the temporary of the chosen output shows
// up (with bytes in it, if it can be caught that late).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace forcenet::testing {

namespace fs = std::filesystem;

// The temporaries of output `name` in `dir`.
inline std::vector<fs::path> temporaries_of(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind("." + name + ".tmp.", 0) == 0) out.push_back(it->path());
  return out;
}

struct KillResult {
  bool killed = false;          // SIGKILL ended the process (not a normal exit)
  bool temporary_seen = false;  // the output's temporary existed when it was killed
  std::uintmax_t bytes = 0;     // its size then
  int exit_status = -1;         // when it ended on its own
};

// Runs argv[0] with argv; once `ready()` holds (e.g. "the previous stage is
// on disk"), waits for the temporary of `name` in `dir` and kills the process
// as soon as it holds bytes, or at first sight if `at_first_sight`.
inline KillResult kill_during_write(const std::vector<std::string>& argv, const fs::path& dir, const std::string& name,
                                    const std::function<bool()>& ready, bool at_first_sight,
                                    std::chrono::seconds timeout = std::chrono::seconds(120)) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return {};
  if (child == 0) {
    // Quiet child: its stdout and stderr are not part of the test.
    const int null = ::open("/dev/null", 1);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  KillResult r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool armed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) {
      r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return r;  // finished before it could be caught
    }
    if (!armed) armed = ready();
    if (armed) {
      const auto temps = temporaries_of(dir, name);
      if (!temps.empty()) {
        std::error_code ec;
        const auto size = fs::file_size(temps.front(), ec);
        if (at_first_sight || (!ec && size > 0)) {
          ::kill(child, SIGKILL);
          ::waitpid(child, &status, 0);
          r.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
          // The temporary is still there if the kill came before the rename.
          const auto left = temporaries_of(dir, name);
          r.temporary_seen = !left.empty();
          if (r.temporary_seen) r.bytes = fs::file_size(left.front(), ec);
          return r;
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  return r;
}

// Tries a kill up to `attempts` times (each on a fresh start made by
// `prepare`), waiting for bytes in the temporary first and, from the second
// half of the attempts on, killing at first sight. Returns the first attempt
// that killed the process with its temporary on disk.
inline KillResult kill_during_write_retrying(const std::function<void()>& prepare, const std::vector<std::string>& argv,
                                             const fs::path& dir, const std::string& name,
                                             const std::function<bool()>& ready, int attempts = 6) {
  KillResult r;
  for (int a = 0; a < attempts; ++a) {
    prepare();
    r = kill_during_write(argv, dir, name, ready, a >= attempts / 2);
    if (r.killed && r.temporary_seen) return r;
  }
  return r;
}

// Runs argv with extra environment variables ("NAME=value"), output to
// /dev/null; returns the wait status.
inline int run_with_environment(const std::vector<std::string>& argv, const std::vector<std::string>& environment) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    for (const auto& e : environment) ::putenv(const_cast<char*>(e.c_str()));
    const int null = ::open("/dev/null", 1);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

}  // namespace forcenet::testing
