// Running gnuplot on a script as a child process (no shell) and publishing
// its outputs atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace forcenet::figures::detail {

// The gnuplot executable on PATH; throws forcenet::Error when there is none.
std::filesystem::path find_gnuplot();

// Runs `gnuplot -d -e "out_png='..';out_svg='..'" SCRIPT` in the script's
// directory with the outputs going to temporary names there; on success
// renames them to `outputs` (same order as the variables: png then svg).
// On failure removes the temporaries and throws forcenet::Error with
// gnuplot's first error line.
void run_gnuplot(const std::filesystem::path& script, const std::vector<std::filesystem::path>& outputs);

}  // namespace forcenet::figures::detail
