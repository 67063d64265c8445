/* LD_PRELOAD shim for the durability and full-disk tests
 * (test_durable_writes.cpp). It watches the atomic writes of forcenet's
 * outputs, i.e. the temporaries ".NAME.tmp.*" that write_file_atomically puts
 * beside NAME, and can do two things:
 *
 *   FORCENET_SHIM_LOG=FILE   append one line per system call on a temporary
 *                            or its directory, in the order they happen:
 *                              write NAME BYTES      (write / writev)
 *                              fsync NAME            (fsync / fdatasync)
 *                              close NAME
 *                              rename NAME           (the temporary renamed over NAME)
 *                              fsync-dir DIRECTORY   (fsync of an open directory)
 *                            NAME is the final file name (basename), so the
 *                            lines of several outputs can be told apart.
 *   FORCENET_SHIM_ENOSPC=NAME  make writes into the temporary of NAME (or into
 *                            NAME itself, if it is written in place) fail with
 *                            ENOSPC, as on a full file system:
 *     FORCENET_SHIM_ENOSPC_AFTER=N  accept the first N bytes of each such file
 *                            first (the disk fills up part-way; default 0)
 *     FORCENET_SHIM_ENOSPC_SKIP=K   let the first K such files be written
 *                            whole (e.g. 1: fail the second checkpoint)
 *
 *   FORCENET_SHIM_NO_FSYNC=1  make fsync and fdatasync return 0 at once
 *                            without syncing (what an option to skip them
 *                            would save: docs/reliability.md, "Cost of the fsyncs")
 *
 * With none of these set the shim passes every call through unchanged. */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);
typedef int (*fd_fn)(int);
typedef int (*rename_fn)(const char*, const char*);
typedef int (*renameat_fn)(int, const char*, int, const char*);

static write_fn real_write(void) {
  static write_fn f = NULL;
  if (!f) f = (write_fn)dlsym(RTLD_NEXT, "write");
  return f;
}

static const char* base_name(const char* path) {
  const char* slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

/* The final name that a temporary's basename ".NAME.tmp.TAG" stands for, or
 * NULL if `base` is not such a temporary. Written into out (size n). */
static const char* final_name_of(const char* base, char* out, size_t n) {
  if (base[0] != '.') return NULL;
  const char* tmp = strstr(base + 1, ".tmp.");
  if (!tmp || tmp == base + 1) return NULL;
  const char* last;
  while ((last = strstr(tmp + 1, ".tmp.")) != NULL) tmp = last;  /* NAME may contain ".tmp." */
  const size_t len = (size_t)(tmp - (base + 1));
  if (len + 1 > n) return NULL;
  memcpy(out, base + 1, len);
  out[len] = '\0';
  return out;
}

/* The path an open descriptor names, or NULL. */
static const char* path_of(int fd, char* out, size_t n) {
  char link[64];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t r = readlink(link, out, n - 1);
  if (r <= 0) return NULL;
  out[r] = '\0';
  return out;
}

static int is_directory(int fd) {
  struct stat st;
  return fstat(fd, &st) == 0 && S_ISDIR(st.st_mode);
}

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;

static void log_line(const char* what, const char* name, long long bytes) {
  const char* file = getenv("FORCENET_SHIM_LOG");
  if (!file) return;
  char line[PATH_MAX + 64];
  int len = bytes >= 0 ? snprintf(line, sizeof line, "%s %s %lld\n", what, name, bytes)
                       : snprintf(line, sizeof line, "%s %s\n", what, name);
  if (len <= 0) return;
  if ((size_t)len >= sizeof line) len = (int)sizeof line - 1;
  pthread_mutex_lock(&lock);
  const int fd = open(file, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd >= 0) {
    (void)real_write()(fd, line, (size_t)len);
    close(fd);
  }
  pthread_mutex_unlock(&lock);
}

/* The final name of the output that fd writes (its temporary, or the file
 * itself when it is the ENOSPC target written in place), or NULL. */
static const char* output_of(int fd, char* out, size_t n) {
  if (fd <= 2) return NULL;
  char path[PATH_MAX];
  if (!path_of(fd, path, sizeof path)) return NULL;
  const char* base = base_name(path);
  if (final_name_of(base, out, n)) return out;
  const char* target = getenv("FORCENET_SHIM_ENOSPC");
  if (target && strcmp(base, target) == 0 && strlen(base) < n) {
    strcpy(out, base);
    return out;
  }
  return NULL;
}

/* ENOSPC state: which file is being filled and how much it took. */
static ino_t full_inode = 0;
static long long full_bytes = 0;
static long files_seen = 0;

/* How many of `count` bytes a write into fd (output `name`) may still put on
 * the "disk"; -1 when the shim does not restrict it. */
static long long room_for(int fd, const char* name, size_t count) {
  const char* target = getenv("FORCENET_SHIM_ENOSPC");
  if (!target || strcmp(name, target) != 0) return -1;
  struct stat st;
  if (fstat(fd, &st) != 0) return -1;
  const char* after = getenv("FORCENET_SHIM_ENOSPC_AFTER");
  const char* skip = getenv("FORCENET_SHIM_ENOSPC_SKIP");
  const long long limit = after ? atoll(after) : 0;
  pthread_mutex_lock(&lock);
  if (st.st_ino != full_inode) {
    full_inode = st.st_ino;
    full_bytes = 0;
    ++files_seen;
  }
  long long room = -1;
  if (files_seen > (skip ? atol(skip) : 0)) {
    room = limit - full_bytes;
    if (room < 0) room = 0;
    if ((unsigned long long)room > count) room = (long long)count;
    full_bytes += room;
  }
  pthread_mutex_unlock(&lock);
  return room;
}

ssize_t write(int fd, const void* buf, size_t count) {
  char name[PATH_MAX];
  if (!output_of(fd, name, sizeof name)) return real_write()(fd, buf, count);
  const long long room = room_for(fd, name, count);
  if (room == 0 && count > 0) {
    errno = ENOSPC;
    return -1;
  }
  const ssize_t r = real_write()(fd, buf, room < 0 ? count : (size_t)room);
  if (r > 0) log_line("write", name, r);
  return r;
}

ssize_t writev(int fd, const struct iovec* iov, int n) {
  static writev_fn real = NULL;
  if (!real) real = (writev_fn)dlsym(RTLD_NEXT, "writev");
  char name[PATH_MAX];
  if (!output_of(fd, name, sizeof name)) return real(fd, iov, n);
  size_t count = 0;
  for (int k = 0; k < n; ++k) count += iov[k].iov_len;
  const long long room = room_for(fd, name, count);
  if (room == 0 && count > 0) {
    errno = ENOSPC;
    return -1;
  }
  ssize_t r;
  if (room < 0 || (size_t)room == count) {
    r = real(fd, iov, n);
  } else {  /* a short write of the first `room` bytes, as a filling disk gives */
    r = 0;
    for (int k = 0; k < n && r < room; ++k) {
      size_t part = iov[k].iov_len;
      if ((long long)part > room - r) part = (size_t)(room - r);
      const ssize_t w = real_write()(fd, iov[k].iov_base, part);
      if (w < 0) return r > 0 ? r : -1;
      r += w;
    }
  }
  if (r > 0) log_line("write", name, r);
  return r;
}

static int synced(const char* symbol, int fd) {
  fd_fn real = (fd_fn)dlsym(RTLD_NEXT, symbol);
  char name[PATH_MAX];
  if (output_of(fd, name, sizeof name)) {
    log_line("fsync", name, -1);
  } else if (fd > 2 && is_directory(fd)) {
    char path[PATH_MAX];
    if (path_of(fd, path, sizeof path)) log_line("fsync-dir", path, -1);
  }
  const char* skip = getenv("FORCENET_SHIM_NO_FSYNC");
  if (skip && strcmp(skip, "1") == 0) return 0;
  return real(fd);
}

int fsync(int fd) { return synced("fsync", fd); }

int syncfs(int fd) {
  fd_fn real = (fd_fn)dlsym(RTLD_NEXT, "syncfs");
  char path[PATH_MAX];
  if (fd > 2 && is_directory(fd) && path_of(fd, path, sizeof path)) log_line("syncfs", path, -1);
  const char* skip = getenv("FORCENET_SHIM_NO_FSYNC");
  if (skip && strcmp(skip, "1") == 0) return 0;
  return real(fd);
}
int fdatasync(int fd) { return synced("fdatasync", fd); }

int close(int fd) {
  static fd_fn real = NULL;
  if (!real) real = (fd_fn)dlsym(RTLD_NEXT, "close");
  char name[PATH_MAX];
  if (getenv("FORCENET_SHIM_LOG") && output_of(fd, name, sizeof name)) log_line("close", name, -1);
  return real(fd);
}

static void log_rename(const char* from, const char* to) {
  char name[PATH_MAX];
  if (final_name_of(base_name(from), name, sizeof name) && strcmp(name, base_name(to)) == 0)
    log_line("rename", name, -1);
}

int rename(const char* from, const char* to) {
  static rename_fn real = NULL;
  if (!real) real = (rename_fn)dlsym(RTLD_NEXT, "rename");
  const int r = real(from, to);
  if (r == 0) log_rename(from, to);
  return r;
}

int renameat(int from_dir, const char* from, int to_dir, const char* to) {
  static renameat_fn real = NULL;
  if (!real) real = (renameat_fn)dlsym(RTLD_NEXT, "renameat");
  const int r = real(from_dir, from, to_dir, to);
  if (r == 0) log_rename(from, to);
  return r;
}
