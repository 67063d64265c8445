// Finding gnuplot on PATH and running it on one script, outputs under temporary names renamed on success.
#include "gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <system_error>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

extern char** environ;

namespace forcenet::figures::detail {
namespace fs = std::filesystem;

fs::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    // an empty PATH entry means the current directory
    const fs::path dir = end == start ? fs::path(".") : fs::path(dirs.substr(start, end - start));
    fs::path candidate = dir / "gnuplot";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  throw Error("gnuplot not found on PATH (install the Debian package gnuplot-nox)");
}

namespace {

// The line of gnuplot's stderr that says what went wrong: its error lines look
// like `"NAME.gp" line 12: undefined variable: x`; warnings are skipped.
std::string first_error_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, fallback;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (line.find("warning") != std::string::npos) continue;
    if (line.front() == '"' && line.find("line ") != std::string::npos) return line;
    if (fallback.empty()) fallback = line;
  }
  return fallback.empty() ? std::string("no message") : fallback;
}

std::string quote_single(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

std::atomic<unsigned> temp_counter{0};

}  // namespace

void run_gnuplot(const fs::path& script, const std::vector<fs::path>& outputs) {
  const fs::path gnuplot = find_gnuplot();
  const fs::path dir = script.parent_path().empty() ? fs::path(".") : script.parent_path();
  const std::string tag = ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter++);

  std::vector<fs::path> temps;
  static const char* const kVariables[] = {"out_png", "out_svg", "out_3", "out_4"};
  std::string assignments;
  for (std::size_t k = 0; k < outputs.size() && k < 4; ++k) {
    // a dot-name in the same directory, so the rename cannot cross file systems
    temps.push_back(outputs[k].parent_path() / (std::string(".").append(outputs[k].filename().string()).append(tag)));
    if (!assignments.empty()) assignments += ";";
    assignments += std::string(kVariables[k]) + "=" + quote_single(fs::absolute(temps.back()).string());
  }
  auto remove_temps = [&] {
    std::error_code ec;
    for (const auto& t : temps) fs::remove(t, ec);
  };

  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw Error(std::string("gnuplot: cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());

  std::string arg0 = gnuplot.string(), arg1 = "-d", arg2 = "-e", arg4 = script.filename().string();
  std::vector<char*> argv = {arg0.data(), arg1.data(), arg2.data(), assignments.data(), arg4.data(), nullptr};
  pid_t pid = 0;
  int rc = ::posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    throw Error("cannot start " + gnuplot.string() + ": " + std::strerror(rc));
  }
  std::string err;
  char buffer[4096];
  for (;;) {
    ssize_t n = ::read(pipe_fd[0], buffer, sizeof buffer);
    if (n > 0) err.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    remove_temps();
    throw Error("gnuplot failed on " + script.string() + ": " + first_error_line(err));
  }
  for (std::size_t k = 0; k < temps.size(); ++k) {
    std::error_code ec;
    if (!fs::exists(temps[k], ec) || fs::file_size(temps[k], ec) == 0) {
      remove_temps();
      throw Error("gnuplot wrote no " + outputs[k].filename().string() + " from " + script.string() +
                  (err.empty() ? std::string() : ": " + first_error_line(err)));
    }
  }
  for (std::size_t k = 0; k < temps.size(); ++k) {
    try {
      // by the project's output rules: a device or FIFO is written in place, a link's target replaced
      io::install_file(temps[k], outputs[k]);
    } catch (...) {
      remove_temps();
      throw;
    }
  }
}

}  // namespace forcenet::figures::detail
