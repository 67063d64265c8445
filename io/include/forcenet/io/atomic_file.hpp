// Writing a file so that a failure never leaves half of it: the content goes
// to a temporary file beside the target, which is renamed over the target only
// once everything was written and flushed.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace forcenet::io {

// Calls write(stream) on a temporary file in the target's directory, then
// renames it to `path`. If write throws or the stream fails, the temporary
// file is removed, `path` is untouched, and the error propagates (as
// forcenet::Error for I/O failures).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace forcenet::io
