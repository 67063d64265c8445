/* LD_PRELOAD shim for the SIGKILL tests (test_kill_during_write_outputs.cpp):
 * kills the process at an exact point of writing one output, so that the test
 * does not depend on catching a short write by polling.
 *
 *   FORCENET_KILL_NAME  the output's final file name, e.g. "stages.csv"
 *   FORCENET_KILL_AT    "write": in the middle of a write() / writev() into the
 *                       output's temporary (half the buffer written first);
 *                       "rename": when the finished temporary is about to be
 *                       renamed over the final name
 *   FORCENET_KILL_SKIP  let this many such events pass first (default 0), e.g.
 *                       1 to kill during the second time the output is written
 *
 * Unset FORCENET_KILL_NAME: the shim does nothing. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long events = 0;
static ino_t last_inode = 0;  /* the temporary seen last: one event per temporary file */

static const char* base_name(const char* path) {
  const char* slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

static int wanted(const char* mode) {
  const char* at = getenv("FORCENET_KILL_AT");
  return getenv("FORCENET_KILL_NAME") && at && strcmp(at, mode) == 0;
}

static long skip(void) {
  const char* s = getenv("FORCENET_KILL_SKIP");
  return s ? atol(s) : 0;
}

/* Is fd the temporary ".NAME.tmp.*" of the watched output? */
static int is_temporary(int fd) {
  char link[64], path[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = '\0';
  const char* name = getenv("FORCENET_KILL_NAME");
  char prefix[PATH_MAX];
  snprintf(prefix, sizeof prefix, ".%s.tmp.", name);
  return strncmp(base_name(path), prefix, strlen(prefix)) == 0;
}

/* Counts each temporary file once; true when this one is to be killed. */
static int strike(int fd) {
  struct stat st;
  if (fstat(fd, &st) != 0) return 0;
  if (st.st_ino != last_inode) {
    last_inode = st.st_ino;
    ++events;
  }
  return events > skip();
}

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);
typedef int (*rename_fn)(const char*, const char*);

ssize_t write(int fd, const void* buf, size_t count) {
  static write_fn real = NULL;
  if (!real) real = (write_fn)dlsym(RTLD_NEXT, "write");
  if (wanted("write") && fd > 2 && is_temporary(fd) && strike(fd)) {
    real(fd, buf, count / 2);
    kill(getpid(), SIGKILL);
  }
  return real(fd, buf, count);
}

ssize_t writev(int fd, const struct iovec* iov, int n) {
  static writev_fn real = NULL;
  if (!real) real = (writev_fn)dlsym(RTLD_NEXT, "writev");
  if (wanted("write") && fd > 2 && is_temporary(fd) && strike(fd) && n > 0) {
    static write_fn plain = NULL;
    if (!plain) plain = (write_fn)dlsym(RTLD_NEXT, "write");
    plain(fd, iov[0].iov_base, iov[0].iov_len / 2);
    kill(getpid(), SIGKILL);
  }
  return real(fd, iov, n);
}

int rename(const char* from, const char* to) {
  static rename_fn real = NULL;
  if (!real) real = (rename_fn)dlsym(RTLD_NEXT, "rename");
  if (wanted("rename") && strcmp(base_name(to), getenv("FORCENET_KILL_NAME")) == 0 && ++events > skip())
    kill(getpid(), SIGKILL);
  return real(from, to);
}
