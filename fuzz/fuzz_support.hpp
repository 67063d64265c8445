// Shared bits of the libFuzzer harnesses: every input must either parse or be
// refused with a forcenet::Error; anything else (another exception, a crash, a
// sanitizer report, a failed self-check) is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace forcenet::fuzz {

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what);
  std::abort();
}

inline void check(bool ok, const char* what) {
  if (!ok) finding(what);
}

// Readers that take a path get the input through a file in /dev/shm (or the
// temp dir), one per process and role, rewritten on every run.
inline std::filesystem::path scratch_file(const char* role) {
  static const std::filesystem::path dir =
      std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  return dir / ("forcenet-fuzz-" + std::to_string(::getpid()) + "-" + role);
}

inline std::filesystem::path write_scratch(const char* role, std::string_view data) {
  const auto path = scratch_file(role);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) finding("cannot write the scratch file");
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace forcenet::fuzz
