#include "demo.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "forcenet/error.hpp"

namespace compress_demo {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw forcenet::InputError(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void hold_directory_lock(const std::filesystem::path& dir, const char* what) {
  const std::filesystem::path file = dir / ".lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw forcenet::InputError(file.string() + ": cannot create the lock file: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw forcenet::InputError(dir.string() + ": in use by another compress-demo (" + what +
                                 " is being written there); wait for it to end, or use another --out-dir");
    throw forcenet::InputError(file.string() + ": cannot lock: " + std::strerror(err));
  }
  // The descriptor stays open (and the lock held) until the process ends.
}

namespace {

constexpr std::string_view kBuild = "build = ", kResumed = "resumed_build = ";

bool starts_with(std::string_view line, std::string_view prefix) { return line.substr(0, prefix.size()) == prefix; }

template <class F>
void for_each_line(const std::string& text, F&& f) {
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
    f(std::string_view(text).substr(at, stop - at));
    at = stop;
  }
}

}  // namespace

std::string run_record(const std::string& fingerprint) { return fingerprint + std::string(kBuild) + build_id() + "\n"; }

std::string without_build_lines(const std::string& run_txt) {
  std::string kept;
  kept.reserve(run_txt.size());
  for_each_line(run_txt, [&](std::string_view line) {
    if (!starts_with(line, kBuild) && !starts_with(line, kResumed)) kept += line;
  });
  return kept;
}

std::vector<std::string> recorded_builds(const std::string& run_txt) {
  std::vector<std::string> ids;
  for_each_line(run_txt, [&](std::string_view line) {
    std::string_view rest;
    if (starts_with(line, kBuild)) rest = line.substr(kBuild.size());
    else if (starts_with(line, kResumed)) rest = line.substr(kResumed.size());
    else return;
    const std::size_t end = rest.find_first_of(" \n");
    ids.emplace_back(rest.substr(0, end));
  });
  return ids;
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> single_run_arguments(const Config& cfg) {
  std::vector<std::string> a{"--preset", cfg.preset, "--size", cfg.size};
  if (!cfg.integrator.empty()) a.insert(a.end(), {"--integrator", cfg.integrator});
  if (cfg.dt != 0) a.insert(a.end(), {"--dt", exact(cfg.dt)});
  a.insert(a.end(), {"--restitution", exact(cfg.restitution), "--mu", exact(cfg.mu)});
  if (cfg.relax_window != 0) a.insert(a.end(), {"--relax-window", std::to_string(cfg.relax_window)});
  if (cfg.rho_max != 0) a.insert(a.end(), {"--rho-max", exact(cfg.rho_max)});
  if (cfg.mean_force_cap != 0) a.insert(a.end(), {"--mean-force-cap", exact(cfg.mean_force_cap)});
  if (cfg.damping_limit >= 0) a.insert(a.end(), {"--damping-limit", exact(cfg.damping_limit)});
  if (!cfg.rule.empty()) a.insert(a.end(), {"--zero-force-rule", cfg.rule});
  if (cfg.tangential_damping >= 0) a.insert(a.end(), {"--tangential-damping", exact(cfg.tangential_damping)});
  if (!cfg.wall_friction) a.insert(a.end(), {"--wall-friction", "off"});
  if (cfg.wall_speed_factor != 1) a.insert(a.end(), {"--wall-speed-factor", exact(cfg.wall_speed_factor)});
  if (!cfg.start.empty()) a.insert(a.end(), {"--start", cfg.start});
  if (!cfg.spring_at_cap.empty()) a.insert(a.end(), {"--spring-at-cap", cfg.spring_at_cap});
  if (!cfg.slip_velocity.empty()) a.insert(a.end(), {"--slip-velocity", cfg.slip_velocity});
  if (!cfg.wall_material.empty()) a.insert(a.end(), {"--wall-material", cfg.wall_material});
  if (!cfg.topology) a.push_back("--no-topology");
  if (cfg.vtk) a.push_back("--vtk");
  if (cfg.stop_after != 0) a.insert(a.end(), {"--stop-after", std::to_string(cfg.stop_after)});
  return a;
}

std::string last_state(const std::filesystem::path& dir) {
  std::ifstream in(dir / "progress.txt");
  std::string state;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("state = ", 0) == 0) state = line.substr(8);
  return state;
}

double cpu_seconds(const rusage& ru) {
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(ru.ru_utime) + s(ru.ru_stime);
}

void append_cpu_line(const std::filesystem::path& dir, const std::string& before, double cpu, double wall,
                     const char* how) {
  const auto file = dir / "cpu.txt";
  const bool fresh = !std::filesystem::exists(file);
  std::ofstream out(file, std::ios::app);
  if (fresh)
    out << "# one line per worker process of this realization: user+system CPU seconds, wall seconds, how it ended "
           "('-': not measured)\n";
  char line[96];
  std::snprintf(line, sizeof line, "%.2f %.2f %s\n", cpu, wall, how);
  out << before << line;
}

}  // namespace compress_demo
