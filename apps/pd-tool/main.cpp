// pd-tool: persistence diagrams and topological measures of force networks
// from contact files. Exit codes: 0 success, 2 bad input or usage, 1 any
// other failure (an internal error or an I/O failure while writing).
#include <cstdio>
#include <exception>

#include "common.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pd-tool: persistent homology of granular force networks (forcenet)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pd-tool (forcenet) 0.1.0");
  pdtool::add_diagrams_command(app);
  pdtool::add_betti_command(app);
  pdtool::add_summary_command(app);
  pdtool::add_stats_commands(app);
  pdtool::add_batch_command(app);
  pdtool::add_series_command(app);
  pdtool::add_vtk_command(app);
  pdtool::add_distance_command(app);
  pdtool::add_locate_command(app);
  try {
    app.parse(argc, argv);
    forcenet::io::check_standard_output();  // `> /dev/full` is an error, not silent loss
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pd-tool: %s (see --help)\n", e.what());
    return 2;
  } catch (const forcenet::InputError& e) {
    std::fprintf(stderr, "pd-tool: %s\n", e.what());
    return 2;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "pd-tool: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "pd-tool: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pd-tool: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
