// Writing output so that forcenet never destroys what it does not own and a
// failure never leaves half a file.
//
// What happens depends on what the target is (docs/reliability.md, "Output
// safety"):
//  - a regular file, or nothing yet: the content goes to a temporary file
//    beside it, which is fsynced, renamed over the target, and the directory
//    fsynced, so the target is either the old file or the whole new one, even
//    after a power cut;
//  - a symbolic link: the link is followed (chains and dangling links too) and
//    its final target is written by these rules; the link itself stays;
//  - a character or block device, or a FIFO (/dev/null, /dev/stdout, a pipe):
//    it is opened and written in place; it is never replaced;
//  - a directory, a socket or anything else: refused (InputError).
// Every write, flush, fsync and close is checked. A failure while writing
// (ENOSPC, EIO, EPIPE with SIGPIPE ignored) throws forcenet::Error naming the
// file and the system's message; a target that cannot be opened or created
// (missing directory, no permission) throws InputError.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace forcenet::io {

// How hard an atomic write works to survive a power cut.
enum class Durability {
  // fsync the temporary file before the rename and its directory after it
  // (the default).
  full,
  // rename without any fsync: the old-or-new guarantee holds against crashes
  // of the process, but not against a power cut. For many small outputs whose
  // caller syncs once at the end (sync_directory / syncfs).
  none,
};

// The durability every write_file_atomically call without an explicit one
// uses; process-wide (pd-tool batch --no-fsync sets it, then syncs the
// output directory once at the end).
void set_default_durability(Durability durability);
Durability default_durability();

// Calls write(stream) and delivers the result to `path` by the rules above.
// If write throws or any system call fails, a regular target is untouched, no
// temporary file is left, and the error propagates.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, Durability durability);

// Calls write(stream) on standard output (file descriptor 1), with every
// write checked: a failure throws Error("standard output: write failed: ...").
// std::cout and stdio's stdout are flushed first so the order is kept.
void write_standard_output(const std::function<void(std::ostream&)>& write);

// Flushes std::cout and stdio's stdout and throws Error if anything written
// to standard output so far failed. Applications call it before they exit 0,
// so that `> /dev/full` is an error and not silent data loss.
void check_standard_output();

// Moves a finished file `temporary` (written by another program, e.g.
// gnuplot, in the directory of `target`) to `target` by the rules above: it
// is renamed when that is safe, copied when the target is a device, a FIFO or
// a link into another directory, and removed in every case.
void install_file(const std::filesystem::path& temporary, const std::filesystem::path& target,
                  Durability durability);
void install_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

// fsyncs a directory (after many Durability::none writes into it). Throws
// Error on failure.
void sync_directory(const std::filesystem::path& directory);

// Flushes everything written to the file system that holds `directory`
// (syncfs(2)), then fsyncs the directory: one call that makes many
// Durability::none writes as durable as Durability::full ones. Throws Error.
void sync_file_system(const std::filesystem::path& directory);

}  // namespace forcenet::io
