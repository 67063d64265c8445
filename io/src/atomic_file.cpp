#include "forcenet/io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <streambuf>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "forcenet/error.hpp"

namespace forcenet::io {

namespace fs = std::filesystem;

namespace {

std::atomic<Durability> g_durability{Durability::full};

std::string system_message(int err) { return std::strerror(err != 0 ? err : EIO); }

// A stream buffer over a file descriptor that remembers the first failed
// write(2), so the caller can name the real error (ENOSPC, EIO, EPIPE).
class FdBuffer : public std::streambuf {
public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const noexcept { return error_; }

protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buffer_.size() / 2)) return std::streambuf::xsputn(s, n);
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

private:
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    if (n != 0 && !write_all(pbase(), n)) return false;
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }
  bool write_all(const char* p, std::size_t n) {
    if (error_ != 0) return false;
    while (n > 0) {
      const ssize_t r = ::write(fd_, p, n);
      if (r < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      if (r == 0) {  // no progress and no error: treat as a device that takes nothing
        error_ = EIO;
        return false;
      }
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

// Runs write() on a stream over fd and throws Error naming `name` if any
// write failed.
void write_through(int fd, const std::string& name, const std::function<void(std::ostream&)>& write) {
  FdBuffer buffer(fd);
  std::ostream out(&buffer);
  try {
    write(out);
  } catch (...) {
    // A writer that checks its stream (the DEM's checkpoint) throws its own
    // words when a write fails; the system's reason, with the file, says more.
    if (buffer.error() != 0) throw Error(name + ": write failed: " + system_message(buffer.error()));
    throw;
  }
  out.flush();
  if (!out || buffer.error() != 0) throw Error(name + ": write failed: " + system_message(buffer.error()));
}

void close_checked(int fd, const std::string& name) {
  if (::close(fd) != 0 && errno != EINTR) throw Error(name + ": write failed on close: " + system_message(errno));
}

// What a path names once links are followed.
struct Target {
  enum Kind { missing, regular, in_place, descriptor } kind = missing;
  fs::path path;      // the final path (missing, regular, in_place)
  int fd = -1;        // for descriptor: /dev/stdout, /dev/fd/N, /proc/self/fd/N
  mode_t mode = 0;    // of an existing regular file
};

// /dev/fd/N and /proc/self/fd/N (or /proc/PID/fd/N with our pid) name one of
// our own descriptors: writing there means writing to that descriptor, with
// its offset and O_APPEND, as a shell's `-o /dev/stdout >> log` expects.
int own_descriptor(const fs::path& p) {
  const std::string s = p.lexically_normal().string();
  std::string rest;
  for (const std::string& prefix : {std::string("/dev/fd/"), std::string("/proc/self/fd/"),
                                   "/proc/" + std::to_string(::getpid()) + "/fd/"})
    if (s.rfind(prefix, 0) == 0) rest = s.substr(prefix.size());
  if (rest.empty() || rest.size() > 9 || rest.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoi(rest);
}

Target classify(const fs::path& given) {
  const std::string name = given.string();
  fs::path p = given;
  for (int hops = 0;; ++hops) {
    if (const int fd = own_descriptor(p); fd >= 0) return Target{Target::descriptor, p, fd, 0};
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return Target{Target::missing, p, -1, 0};
      throw InputError(name + ": cannot write: " + system_message(errno));
    }
    if (S_ISLNK(st.st_mode)) {
      if (hops >= 40) throw InputError(name + ": cannot write: too many levels of symbolic links");
      std::error_code ec;
      const fs::path link = fs::read_symlink(p, ec);
      if (ec) throw InputError(name + ": cannot read the symbolic link " + p.string() + ": " + ec.message());
      p = link.is_absolute() ? link : p.parent_path() / link;
      continue;
    }
    if (S_ISREG(st.st_mode)) return Target{Target::regular, p, -1, static_cast<mode_t>(st.st_mode & 07777)};
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) || S_ISFIFO(st.st_mode)) return Target{Target::in_place, p, -1, 0};
    if (S_ISDIR(st.st_mode))
      throw InputError(name + ": is a directory, not a file name (give a file inside it)");
    throw InputError(name + ": is a socket or another special file; refusing to write to it");
  }
}

fs::path temporary_beside(const fs::path& path) {
  // Unique per process and call; starts with '.' so a glob of outputs skips it.
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const auto tag = std::to_string(::getpid()) + "." + std::to_string(rng() % 1000000007ULL);
  std::string name(1, '.');  // built by appending: GCC 12 warns falsely on "." + std::string
  name += path.filename().string();
  name += ".tmp.";
  name += tag;
  return path.parent_path() / name;
}

fs::path directory_of(const fs::path& p) { return p.parent_path().empty() ? fs::path(".") : p.parent_path(); }

void fsync_directory(const fs::path& dir, const std::string& name) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw Error(name + ": written, but cannot open its directory to sync it: " + system_message(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems cannot sync a directory; the rename is as durable as they allow.
  if (rc != 0 && err != EINVAL && err != ENOTSUP)
    throw Error(name + ": written, but syncing its directory failed: " + system_message(err));
}

void fsync_file(int fd, const std::string& name) {
  if (::fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP)
    throw Error(name + ": write failed on fsync: " + system_message(errno));
}

// Temporary file beside target.path, written, synced and renamed over it.
void write_regular(const Target& target, const std::string& name, const std::function<void(std::ostream&)>& write,
                   Durability durability) {
  if (target.path.filename().empty() || target.path.filename() == "." || target.path.filename() == "..")
    throw InputError(name + ": not a file name");
  const fs::path temp = temporary_beside(target.path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(name + ": cannot write: " + system_message(errno));
  bool open = true;
  try {
    // A replaced file keeps its permissions (the umask applies only to new files).
    if (target.kind == Target::regular) (void)::fchmod(fd, target.mode);
    write_through(fd, name, write);
    if (durability == Durability::full) fsync_file(fd, name);
    open = false;
    close_checked(fd, name);
    if (::rename(temp.c_str(), target.path.c_str()) != 0)
      throw Error(name + ": cannot rename the finished file into place: " + system_message(errno));
  } catch (...) {
    if (open) ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (durability == Durability::full) fsync_directory(directory_of(target.path), name);
}

void write_in_place(const Target& target, const std::string& name, const std::function<void(std::ostream&)>& write) {
  // No O_CREAT: a device that vanished is not recreated as a file. A FIFO
  // blocks here until a reader opens it, as with a shell's redirection.
  int fd = -1;
  do fd = ::open(target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  while (fd < 0 && errno == EINTR);
  if (fd < 0) throw InputError(name + ": cannot write: " + system_message(errno));
  try {
    write_through(fd, name, write);
  } catch (...) {
    ::close(fd);
    throw;
  }
  close_checked(fd, name);
}

void write_descriptor(int fd, const std::string& name, const std::function<void(std::ostream&)>& write) {
  std::cout.flush();
  std::fflush(stdout);
  if (::fcntl(fd, F_GETFD) < 0) throw InputError(name + ": cannot write: descriptor " + std::to_string(fd) + " is not open");
  write_through(fd, name, write);
}

void deliver(const fs::path& path, const std::function<void(std::ostream&)>& write, Durability durability) {
  if (path.empty()) throw InputError("an empty output file name");
  const std::string name = path.string();
  const Target target = classify(path);
  switch (target.kind) {
    case Target::missing:
    case Target::regular: write_regular(target, name, write, durability); return;
    case Target::in_place: write_in_place(target, name, write); return;
    case Target::descriptor: write_descriptor(target.fd, name, write); return;
  }
}

}  // namespace

void set_default_durability(Durability durability) { g_durability.store(durability); }
Durability default_durability() { return g_durability.load(); }

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  deliver(path, write, default_durability());
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write,
                           Durability durability) {
  deliver(path, write, durability);
}

void write_standard_output(const std::function<void(std::ostream&)>& write) {
  write_descriptor(STDOUT_FILENO, "standard output", write);
}

void check_standard_output() {
  std::cout.flush();
  const bool cout_failed = !std::cout;
  errno = 0;
  const bool stdio_failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  if (cout_failed || stdio_failed) throw Error("standard output: write failed: " + system_message(errno));
}

void install_file(const fs::path& temporary, const fs::path& target, Durability durability) {
  const std::string name = target.string();
  auto copy_from_temporary = [&](std::ostream& out) {
    const int in = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
    if (in < 0) throw Error(temporary.string() + ": cannot read: " + system_message(errno));
    std::vector<char> chunk(std::size_t{1} << 16);
    for (;;) {
      const ssize_t n = ::read(in, chunk.data(), chunk.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int err = errno;
        ::close(in);
        throw Error(temporary.string() + ": cannot read: " + system_message(err));
      }
      if (n == 0) break;
      out.write(chunk.data(), n);
      if (!out) break;
    }
    ::close(in);
  };
  try {
    const Target t = classify(target);
    std::error_code ec;
    const bool same_directory =
        (t.kind == Target::missing || t.kind == Target::regular) &&
        fs::equivalent(directory_of(t.path), directory_of(temporary), ec) && !ec;
    if (same_directory) {
      if (durability == Durability::full) {
        const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw Error(temporary.string() + ": cannot open to sync: " + system_message(errno));
        const int rc = ::fsync(fd);
        const int err = errno;
        ::close(fd);
        if (rc != 0 && err != EINVAL && err != ENOTSUP) throw Error(name + ": write failed on fsync: " + system_message(err));
      }
      if (::rename(temporary.c_str(), t.path.c_str()) != 0)
        throw Error(name + ": cannot rename the finished file into place: " + system_message(errno));
      if (durability == Durability::full) fsync_directory(directory_of(t.path), name);
      return;
    }
    switch (t.kind) {
      case Target::missing:
      case Target::regular: write_regular(t, name, copy_from_temporary, durability); break;
      case Target::in_place: write_in_place(t, name, copy_from_temporary); break;
      case Target::descriptor: write_descriptor(t.fd, name, copy_from_temporary); break;
    }
  } catch (...) {
    ::unlink(temporary.c_str());
    throw;
  }
  ::unlink(temporary.c_str());
}

void install_file(const fs::path& temporary, const fs::path& target) {
  install_file(temporary, target, default_durability());
}

void sync_directory(const fs::path& directory) { fsync_directory(directory, directory.string()); }

void sync_file_system(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw Error(directory.string() + ": cannot open to sync: " + system_message(errno));
  const int rc = ::syncfs(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw Error(directory.string() + ": syncing its file system failed: " + system_message(err));
  fsync_directory(directory, directory.string());
}

}  // namespace forcenet::io
