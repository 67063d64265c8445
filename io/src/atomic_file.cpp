#include "forcenet/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include "forcenet/error.hpp"

namespace forcenet::io {

namespace {
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  // Unique per process and call; starts with '.' so a glob of outputs skips it.
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const auto tag = std::to_string(::getpid()) + "." + std::to_string(rng() % 1000000007ULL);
  std::string name(1, '.');  // built by appending: GCC 12 warns falsely on "." + std::string
  name += path.filename().string();
  name += ".tmp.";
  name += tag;
  return path.parent_path() / name;
}
}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  if (path.filename().empty()) throw InputError(path.string() + ": not a file name");
  const auto temp = temporary_beside(path);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
      write(out);
      out.flush();
      if (!out) throw Error(path.string() + ": write failed: " + std::strerror(errno));
    }
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) throw Error(path.string() + ": cannot rename the finished file into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

}  // namespace forcenet::io
