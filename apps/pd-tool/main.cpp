// pd-tool: persistence diagrams and topological measures of force networks
// from contact files. Exit codes: 0 success, 2 bad input or usage, 1 any
// other failure (an internal error or an I/O failure while writing), 128 + N
// when signal N (SIGINT, SIGTERM) stopped a batch or series.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "common.hpp"
#include "forcenet/version.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

namespace pdtool {
void add_track_command(CLI::App& app);  // cmd_track.cpp
}  // namespace pdtool

namespace {

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The closest of `names` to `typed`, if it is close enough to be a slip.
std::string nearest(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, typed.size() / 3) + 1;
  for (const auto& n : names) {
    const auto d = edit_distance(typed, n);
    if (d < best_distance) {
      best = n;
      best_distance = d;
    }
  }
  // A prefix ("summ") is as good a guess as a slip.
  if (best.empty())
    for (const auto& n : names)
      if (typed.size() >= 3 && n.rfind(typed, 0) == 0) return n;
  return best;
}

// Spellings that pd-tool once accepted, refused with what to write instead.
const char* renamed(const std::string& arg) {
  if (arg == "--serial") return "--serial is gone: -j 1 (--jobs 1) computes on one thread";
  if (arg == "--space-dim" || arg.rfind("--space-dim=", 0) == 0)
    return "--space-dim is now --dim (the spatial dimension in every subcommand; the homology dimension is --hom-dim)";
  return nullptr;
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "pd-tool: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pd-tool: persistent homology of granular force networks (forcenet)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pd-tool (forcenet) ") + forcenet::kVersion);
  pdtool::add_diagrams_command(app);
  pdtool::add_betti_command(app);
  pdtool::add_summary_command(app);
  pdtool::add_stats_commands(app);
  pdtool::add_batch_command(app);
  pdtool::add_series_command(app);
  pdtool::add_vtk_command(app);
  pdtool::add_distance_command(app);
  pdtool::add_locate_command(app);
  pdtool::add_track_command(app);
  pdtool::remember_arguments(argc, argv);

  std::vector<std::string> commands;
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(sub->get_name());
  CLI::App* chosen = nullptr;
  if (argc > 1 && argv[1][0] != '-') {
    const std::string typed = argv[1];
    if (std::find(commands.begin(), commands.end(), typed) == commands.end()) {
      const auto guess = nearest(typed, commands);
      std::string all;
      for (const auto& c : commands) all += (all.empty() ? "" : ", ") + c;
      return usage_error("unknown subcommand '" + typed + "'" + (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
                         " (subcommands: " + all + ")");
    }
    chosen = app.get_subcommand(typed);
  }
  for (int k = 1; k < argc; ++k)
    if (const char* hint = renamed(argv[k])) return usage_error(hint);

  try {
    app.parse(argc, argv);
    forcenet::io::check_standard_output();  // `> /dev/full` is an error, not silent loss
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    // An unknown option: name it, and the nearest real one.
    std::string message = e.what();
    if (chosen) {
      for (int k = 2; k < argc; ++k) {
        const std::string arg = argv[k];
        if (arg.rfind("--", 0) != 0) continue;
        const std::string name = arg.substr(0, arg.find('='));
        std::vector<std::string> names;
        for (const auto* opt : chosen->get_options())
          for (const auto& l : opt->get_lnames()) names.push_back("--" + l);
        if (std::find(names.begin(), names.end(), name) != names.end()) continue;
        const auto guess = nearest(name, names);
        message = chosen->get_name() + ": unknown option " + name + (guess.empty() ? "" : "; did you mean " + guess + "?");
        break;
      }
    }
    return usage_error(message + " (see pd-tool " + (chosen ? chosen->get_name() + " " : "") + "--help)");
  } catch (const CLI::ParseError& e) {
    // CLI11 names an option by its long name: say -j if the user typed -j.
    std::string message = e.what();
    if (chosen)
      for (const auto* opt : chosen->get_options()) {
        if (opt->get_snames().empty() || opt->get_lnames().empty()) continue;
        const std::string long_name = "--" + opt->get_lnames().front(), short_name = "-" + opt->get_snames().front();
        if (message.rfind(long_name + ":", 0) == 0 &&
            pdtool::typed_option({short_name.c_str(), long_name.c_str()}) == short_name)
          message.replace(0, long_name.size(), short_name);
      }
    return usage_error(message + " (see --help)");
  } catch (const pdtool::Interrupted& e) {
    std::fprintf(stderr, "pd-tool %s\n", e.what());
    return 128 + e.signal();
  } catch (const forcenet::InputError& e) {
    return usage_error(e.what());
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
