// docs/reproduction.md is regenerated from the committed data (docs/data) by
// the command the page itself shows: run that command in a scratch copy of the
// repository's layout and compare what it writes with what is committed. A
// page edited by hand, data changed without regenerating the page, or a
// command on the page that no longer reproduces it all fail here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace fs = std::filesystem;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

const fs::path kSource = FORCENET_SOURCE_DIR;

// The regenerate command: the one line of the page's last sh block that
// starts with "repro-report ".
std::string regenerate_command(const std::string& page) {
  std::istringstream in(page);
  std::string line, found;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      in_block = !in_block;
      continue;
    }
    if (in_block && line.rfind("repro-report ", 0) == 0) found = line;
  }
  return found;
}

// The page's arguments split at spaces; the regenerate command quotes nothing
// (its paths are repository-relative and have no spaces), so a quote is an error.
std::vector<std::string> words(const std::string& command) {
  std::vector<std::string> out;
  std::istringstream in(command);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

}  // namespace

TEST(CommittedPage, RegeneratesFromDocsDataByItsOwnCommand) {
  const std::string committed = read_text(kSource / "docs" / "reproduction.md");
  ASSERT_FALSE(committed.empty()) << "docs/reproduction.md is missing";
  const std::string command = regenerate_command(committed);
  ASSERT_FALSE(command.empty()) << "docs/reproduction.md shows no repro-report command";
  ASSERT_EQ(command.find_first_of("'\"\\$`"), std::string::npos) << "unexpected quoting in: " << command;
  const auto argv = words(command);

  // Every path the command names is under docs/ (the data, the figures, the
  // page), relative to the repository's root.
  std::string out_arg, figures_arg;
  for (std::size_t k = 1; k < argv.size(); ++k) {
    const std::string& a = argv[k];
    if (a == "--out" && k + 1 < argv.size()) out_arg = argv[k + 1];
    if (a == "--figures-dir" && k + 1 < argv.size()) figures_arg = argv[k + 1];
    const auto eq = a.find('=');
    const std::string path = eq == std::string::npos ? a : a.substr(eq + 1);
    if (a.rfind("--", 0) == 0 && eq == std::string::npos) continue;
    EXPECT_NE(path.front(), '/') << "absolute path in the regenerate command: " << a;
    EXPECT_EQ(path.find(".."), std::string::npos) << "path leaving the repository: " << a;
  }
  ASSERT_EQ(out_arg, "docs/reproduction.md");
  ASSERT_FALSE(figures_arg.empty()) << "the command must name --figures-dir";
  EXPECT_NE(command.find(" --draw-figures"), std::string::npos) << "figures must be drawn from the committed tables";

  // A scratch root whose docs/data is the committed data (read only through a
  // link); the page and its figures are written beside it, by what README.md
  // promises does it: `scripts/reproduce.sh --report-only` (which takes the
  // sizes from docs/data/commands.txt and runs repro-report). The page prints
  // the arguments repro-report was given, so a page equal to the committed one
  // also shows that the script ran the page's own command.
  const fs::path root = scratch_dir("committed-page");
  fs::create_directories(root / "docs");
  fs::create_directories(root / "scripts");
  fs::create_directory_symlink(kSource / "docs" / "data", root / "docs" / "data");
  fs::copy_file(kSource / "scripts" / "reproduce.sh", root / "scripts" / "reproduce.sh");
  const fs::path build_dir = fs::path(REPRO_REPORT).parent_path().parent_path().parent_path();  // BUILD/apps/report/
  const auto r = run_command("FORCENET_BUILD_DIR=" + shell_quote(build_dir.string()) + " bash " +
                             shell_quote((root / "scripts" / "reproduce.sh").string()) + " --report-only");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::string regenerated = read_text(root / "docs" / "reproduction.md");
  if (regenerated != committed) {
    // Name the first differing line, so the failure says what changed.
    std::istringstream a(committed), b(regenerated);
    std::string la, lb;
    int n = 0;
    while (true) {
      ++n;
      const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
      if (!ga && !gb) break;
      if (!ga || !gb || la != lb) {
        ADD_FAILURE() << "docs/reproduction.md differs from what its command writes, first at line " << n
                      << ":\n  committed:   " << (ga ? la : "(end)") << "\n  regenerated: " << (gb ? lb : "(end)")
                      << "\nregenerate it with the command at the end of the page";
        break;
      }
    }
  }

  // Every figure the page links is written by the command and committed as drawn.
  const std::regex link(R"(\]\((figures/reproduction/[^)]+\.png)\))");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(committed.begin(), committed.end(), link); it != std::sregex_iterator(); ++it)
    linked.insert((*it)[1].str());
  EXPECT_FALSE(linked.empty());
  // gnuplot's PNGs carry no date or path, so the committed figures are the
  // bytes the command draws (with the gnuplot of scripts/install-deps.sh).
  for (const auto& rel : linked) {
    ASSERT_TRUE(fs::exists(root / "docs" / rel)) << rel << " is linked but not written";
    ASSERT_TRUE(fs::exists(kSource / "docs" / rel)) << rel << " is linked but not committed";
    EXPECT_TRUE(read_text(root / "docs" / rel) == read_text(kSource / "docs" / rel))
        << "docs/" << rel << " differs from the figure its command draws";
  }
  fs::remove_all(root);
}

// A machine root as an absolute prefix ("work" -> slash, work, slash).
std::string root_prefix(const char* root) { return std::string("/") + root + "/"; }

// Where text names an absolute path of a machine (one of the roots below, not
// inside a longer word: the rule of docs_have_no_machine_paths);
// npos if nowhere. A plain search: the data are a few MB.
std::size_t machine_path(const std::string& text) {
  for (const char* name : {"work", "root", "home", "tmp"}) {
    const std::string root = root_prefix(name);
    for (std::size_t at = text.find(root); at != std::string::npos; at = text.find(root, at + 1)) {
      const char before = at == 0 ? ' ' : text[at - 1];
      const bool word = std::isalnum(static_cast<unsigned char>(before)) || before == '_' || before == '.' || before == '~';
      if (!word) return at;
    }
  }
  return std::string::npos;
}

// The committed data name no machine's paths (a run.txt or commands.txt that
// recorded where it ran would put them on the page or in the repository).
TEST(CommittedPage, DataNameNoMachinePaths) {
  // The search catches what it is for, and leaves relative paths alone.
  ASSERT_NE(machine_path("out_dir = " + root_prefix("work") + "x/runs"), std::string::npos);
  ASSERT_NE(machine_path("--out-dir " + root_prefix("tmp") + "ens"), std::string::npos);
  ASSERT_EQ(machine_path("runs/ens-2d-hertz-small docs/data" + root_prefix("tmp") + "x"), std::string::npos);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource / "docs" / "data")) {
    if (!e.is_regular_file()) continue;
    const auto ext = e.path().extension().string();
    if (ext != ".txt" && ext != ".csv" && ext != ".md") continue;
    ++files;
    const std::string text = read_text(e.path());
    const auto at = machine_path(text);
    EXPECT_EQ(at, std::string::npos) << fs::relative(e.path(), kSource).string() << ": absolute machine path near '"
                                     << (at == std::string::npos ? std::string() : text.substr(at, 40)) << "'";
  }
  // 686 .txt/.csv/.md files are committed under docs/data (2026-12-23).
  EXPECT_GE(files, 686u) << "docs/data holds fewer files than are committed";
}

// reproduce.sh refuses bad size and rho-max options with one line and exit 2, before it
// builds or runs anything.
TEST(CommittedPage, ReproduceScriptRefusesBadSizeOptions) {
  const std::string script = "bash " + shell_quote((kSource / "scripts" / "reproduce.sh").string());
  const struct {
    const char* args;
    const char* says;
  } cases[] = {
      {"--size-for 2d-hertz=big", "--size-for must be PRESET=small or PRESET=paper"},
      {"--size-for 4d-hertz=paper", "--size-for must be PRESET=small or PRESET=paper"},
      {"--size-for 2d-hertz=paper --paper-check 2d-hertz", "--paper-check 2d-hertz: its main ensemble is already at the paper's size"},
      {"--size paper --paper-check 3d-hertz", "--paper-check 3d-hertz: its main ensemble is already at the paper's size"},
      {"--size huge", "--size must be small or paper"},
      {"--rho-max 2d-hertz=high", "--rho-max must be PRESET=RHO"},
      {"--rho-max 2d-hertz=1.5", "--rho-max must be PRESET=RHO"},
      {"--rho-max 0.95", "--rho-max must be PRESET=RHO"},
      {"--refined-set runs/refine", "--refined-set must be PRESET=DIR"},
      {"--refined-set 2d-linear=/tmp/refine", "--refined-set 2d-linear=/tmp/refine: give DIR relative"},
  };
  for (const auto& c : cases) {
    const auto r = run_command("FORCENET_BUILD_DIR=/nonexistent " + script + " --no-build " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
}

// long-runs.sh (the page's DEM runs again, in resumable pieces) refuses bad
// arguments with one line and exit 2 before it runs anything, and --list
// prints every step's command without running one.
// scripts/diagnose/snapshot_overlaps.py places the walls of 2D runs only: a
// 3D run is refused in one line, not measured against walls it does not have.
TEST(CommittedPage, OverlapDiagnosisRefusesA3DRun) {
  const fs::path run = scratch_dir("snapshot-overlaps-3d") / "run-01";
  fs::create_directories(run);
  std::ofstream(run / "run.txt") << "preset = 3d-hertz\nsize = paper\nbox_side = 20\n";
  std::ofstream(run / "stages.csv") << "stage,rho\n0,0.3\n";
  std::ofstream(run / "stage-000.positions") << "# columns: id x y z r\n0 1 1 1 0.5\n";
  const auto r = run_command("/usr/bin/python3 " + shell_quote((kSource / "scripts" / "diagnose" / "snapshot_overlaps.py").string()) +
                             " " + shell_quote(run.string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("a 3D run (preset 3d-hertz); this tool places the walls of 2D grid-start runs only"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
  fs::remove_all(run.parent_path());
}

TEST(CommittedPage, LongRunsScriptChecksItsArgumentsAndListsItsSteps) {
  const std::string script = "bash " + shell_quote((kSource / "scripts" / "long-runs.sh").string());
  // Every run of the script here banks into a scratch folder, never into the committed bank.
  const fs::path bank = scratch_dir("long-runs-bank");
  const std::string in_bank = " --bank " + shell_quote(bank.string());
  const std::string demo = shell_quote("/bin/true");
  const struct {
    std::string args;
    const char* says;
  } cases[] = {
      {"/nonexistent/compress-demo", "is not an executable compress-demo"},
      {demo + " --jobs 0", "--jobs must be a positive integer"},
      {demo + " --runs /tmp/x", "give it relative to the repository's root"},
      {demo + " main-4d-hertz", "unknown step 'main-4d-hertz'"},
      {demo + " --frobnicate", "unknown option '--frobnicate'"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(script + " " + c.args + in_bank);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
  const auto listed = run_command(script + " " + demo + " --runs long-runs-list-test --list" + in_bank);
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  for (const char* want : {"--preset 2d-hertz --size paper --rho-max 0.95 --realizations 10",
                           "--preset 3d-hertz --size paper --rho-max 0.75 --realizations 10",
                           "--preset 2d-linear --size small --realizations 20", "spring-lammps-paper",
                           "scripts/reproduce.sh --no-build --size paper",
                           // each reading's and setting's progress (the default list from sensitivity.sh --settings)
                           "  done: spring-lammps-paper 0 of 2 done, slip-translational-paper 0 of 2 done",
                           "  done: preset 0 of 10 done, mu-0 0 of 10 done",
                           "start-random 0 of 10 done, mu-0-paper 0 of 2 done\n", "(0 of 10 done)"})
    EXPECT_NE(listed.err.find(want), std::string::npos) << want << " in\n" << listed.err;
  EXPECT_FALSE(fs::exists(kSource / "long-runs-list-test")) << "--list made a run directory";
  // A step whose compress-demo fails (realizations stopped by the DEM) does not
  // end the chain: the next steps run, and the script exits 1 naming them all.
  const auto failing = run_command(script + " " + shell_quote("/bin/false") + " --runs long-runs-fail-test small main-2d-hertz" + in_bank);
  EXPECT_EQ(failing.exit_code, 1) << failing.err;
  for (const char* want : {"small 2d-linear: compress-demo exited 1", "going on with the next step",
                           "main-2d-hertz: compress-demo exited 1",
                           "not complete: small 2d-hertz small 2d-linear small 3d-hertz main-2d-hertz"})
    EXPECT_NE(failing.err.find(want), std::string::npos) << want << " in\n" << failing.err;
  EXPECT_FALSE(fs::exists(kSource / "long-runs-fail-test")) << "a run that ran nothing made a run directory";

  // An ensemble whose realizations all finished or were stopped by the DEM
  // (progress.txt) is counted so and not run again: the same binary would stop
  // them at the same step; other failures are counted apart and retried.
  const fs::path runs = kSource / "long-runs-settled-test";
  fs::remove_all(runs);
  const auto write_state = [&](const std::string& ens, int run, const std::string& state) {
    char name[16];
    std::snprintf(name, sizeof name, "run-%02d", run);
    fs::create_directories(runs / ens / name);
    std::ofstream(runs / ens / name / "progress.txt") << "# compress-demo progress\nstate = running\nstate = " << state
                                                       << "\npid = 1\n";
  };
  for (int r = 1; r <= 20; ++r) {
    write_state("ens-2d-linear-small", r,
                r == 11 ? "failed: stage 20 (rho -> 0.890000): a contact was squeezed to 0.25" : "finished");
    write_state("ens-3d-hertz-small", r, r == 3 ? "failed: run-03/stage-004.contacts: No space left on device"
                                                : r == 4 ? "failed: refinement sub-stage 2 below stage 9 (rho -> 0.54): "
                                                           "the simulation blew up"
                                                         : "finished");
  }
  // A realization running now (its pid alive: this test's) is listed with where it is;
  // one whose process is gone (killed without warning) is not.
  for (const auto& [run, pid] : {std::pair{"run-05", std::to_string(::getpid())}, std::pair{"run-06", std::string("999999999")}}) {
    fs::create_directories(runs / "ens-2d-hertz-small" / run);
    std::ofstream(runs / "ens-2d-hertz-small" / run / "progress.txt")
        << "# compress-demo progress\nstate = running\npid = " << pid
        << "\nstage = 12\ntarget_rho = 0.74\nphase = relaxing, window 2\nrho = 0.740000\n";
  }
  const std::string settled_runs = demo + " --runs long-runs-settled-test small" + in_bank;
  const auto counted = run_command(script + " " + settled_runs + " --list");
  EXPECT_EQ(counted.exit_code, 0) << counted.err;
  for (const char* want : {"(19 of 20 done, 1 stopped by the DEM)\n",
                           "(18 of 20 done, 1 stopped by the DEM, 1 failed otherwise)\n",
                           "(0 of 20 done; under way: run-05 at stage 12 (relaxing, window 2), rho 0.740000)\n"})
    EXPECT_NE(counted.err.find(want), std::string::npos) << want << " in\n" << counted.err;
  const auto skipped = run_command(script + " " + shell_quote("/bin/false") + " --runs long-runs-settled-test small" + in_bank);
  EXPECT_EQ(skipped.exit_code, 1) << skipped.err;
  for (const char* want : {"small 2d-linear: every realization finished or was stopped by the DEM",
                           "not complete: small 2d-hertz small 3d-hertz (some"})
    EXPECT_NE(skipped.err.find(want), std::string::npos) << want << " in\n" << skipped.err;
  EXPECT_EQ(skipped.err.find("small 2d-linear: compress-demo exited"), std::string::npos) << skipped.err;

  // The same in the sensitivity study (sensitivity.sh): a setting whose
  // realizations all finished or were stopped by the DEM is collected, not
  // run; the study's exit 1 does not end the chain before mu-0-paper.
  for (int r = 1; r <= 10; ++r)
    write_state("sensitivity/mu-1", r, r <= 2 ? "finished" : "failed: stage 18 (rho -> 0.86): a contact was squeezed");
  const auto study = run_command(script + " " + shell_quote("/bin/false") + " --runs long-runs-settled-test sensitivity" + in_bank);
  EXPECT_EQ(study.exit_code, 1) << study.err;
  for (const char* want : {"sensitivity.sh: mu-1: every realization finished or was stopped by the DEM; nothing to run",
                           "sensitivity: sensitivity.sh exited 1", "sensitivity.sh: mu-0-paper: some realizations failed",
                           "sensitivity mu-0-paper: sensitivity.sh exited 1"})
    EXPECT_NE(study.err.find(want), std::string::npos) << want << " in\n" << study.err;
  EXPECT_EQ(study.err.find("sensitivity.sh: mu-1: some realizations failed"), std::string::npos) << study.err;

  // The bank: after a step, each realization that is done and has its
  // measures.json is copied there with its small files (never its snapshots
  // or checkpoint), and a collected sensitivity setting whole; a runs folder
  // that lacks them gets them back at the start, while one that has a
  // realization with its checkpoint keeps it.
  for (int r : {1, 2, 3}) {
    const fs::path run = runs / "ens-2d-hertz-small" / ("run-0" + std::to_string(r));
    fs::create_directories(run);
    for (const char* f : {"run.txt", "stages.csv", "cpu.txt", "stage-000.contacts", "checkpoint.bin"})
      std::ofstream(run / f) << f << " of run " << r << "\n";
    if (r != 3) std::ofstream(run / "measures.json") << "{}\n";  // run-03 ended before its measures were kept
    std::ofstream(run / "progress.txt") << "state = " << (r == 2 ? "failed: stage 9 (rho -> 0.7): the simulation blew up" : "finished") << "\n";
  }
  std::ofstream(runs / "ens-2d-hertz-small" / "ensemble.txt") << "realizations = 20\n";
  fs::create_directories(runs / "sensitivity-data" / "preset" / "tables");
  std::ofstream(runs / "sensitivity-data" / "preset" / "ensemble.txt") << "realizations = 10\n";
  std::ofstream(runs / "sensitivity-data" / "preset" / "tables" / "transitions.csv") << "rho_J\n0.79\n";
  const auto banked = run_command(script + " " + demo + " --runs long-runs-settled-test bank" + in_bank);
  EXPECT_EQ(banked.exit_code, 0) << banked.err;
  EXPECT_NE(banked.err.find("bank: 3 new or changed in "), std::string::npos) << banked.err;  // 2 runs and a setting
  for (const char* f : {"run.txt", "stages.csv", "cpu.txt", "progress.txt", "measures.json"}) {
    EXPECT_TRUE(fs::exists(bank / "ens-2d-hertz-small" / "run-01" / f)) << f;
    EXPECT_TRUE(fs::exists(bank / "ens-2d-hertz-small" / "run-02" / f)) << f;
  }
  EXPECT_TRUE(fs::exists(bank / "ens-2d-hertz-small" / "ensemble.txt"));
  // ... with the machine it ran on, whose CPU seconds its cpu.txt counts.
  EXPECT_EQ(read_text(bank / "ens-2d-hertz-small" / "run-01" / "machine.txt").rfind("cpu = ", 0), 0u);
  EXPECT_FALSE(fs::exists(bank / "ens-2d-hertz-small" / "run-01" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(bank / "ens-2d-hertz-small" / "run-01" / "stage-000.contacts"));
  EXPECT_FALSE(fs::exists(bank / "ens-2d-hertz-small" / "run-03"));
  EXPECT_EQ(read_text(bank / "sensitivity-data" / "preset" / "tables" / "transitions.csv"), "rho_J\n0.79\n");
  const auto again = run_command(script + " " + demo + " --runs long-runs-settled-test bank" + in_bank);
  EXPECT_NE(again.err.find("bank: 0 new or changed"), std::string::npos) << again.err;
  const auto holds = run_command(script + " " + demo + " --runs long-runs-settled-test --list" + in_bank);
  EXPECT_NE(holds.err.find(": 2 realizations, 1 collected sensitivity settings\n"), std::string::npos) << holds.err;
  // Another machine: a runs folder with only run-02, still with its checkpoint.
  const fs::path fresh = kSource / "long-runs-restore-test";
  fs::remove_all(fresh);
  fs::create_directories(fresh / "ens-2d-hertz-small" / "run-02");
  std::ofstream(fresh / "ens-2d-hertz-small" / "run-02" / "checkpoint.bin") << "its own\n";
  const auto restored = run_command(script + " " + demo + " --runs long-runs-restore-test bank" + in_bank);
  EXPECT_EQ(restored.exit_code, 0) << restored.err;
  EXPECT_NE(restored.err.find("restore: 2 realizations or settings copied from the bank"), std::string::npos)
      << restored.err;
  EXPECT_EQ(read_text(fresh / "ens-2d-hertz-small" / "run-01" / "run.txt"), "run.txt of run 1\n");
  EXPECT_TRUE(fs::exists(fresh / "ens-2d-hertz-small" / "ensemble.txt"));
  EXPECT_TRUE(fs::exists(fresh / "sensitivity-data" / "preset" / "tables" / "transitions.csv"));
  EXPECT_FALSE(fs::exists(fresh / "ens-2d-hertz-small" / "run-02" / "measures.json")) << "the checkpoint was overwritten";
  EXPECT_EQ(read_text(fresh / "ens-2d-hertz-small" / "run-02" / "checkpoint.bin"), "its own\n");
  // The banked runs name their build: another binary may not continue them (the step bank alone runs no DEM).
  std::ofstream(bank / "ens-2d-hertz-small" / "run-01" / "run.txt") << "seed = 1\nbuild = 0123456789ab\n";
  const auto other = run_command(script + " " + demo + " --runs long-runs-restore-test small" + in_bank);
  EXPECT_EQ(other.exit_code, 2) << other.err;
  EXPECT_NE(other.err.find("is build unknown, but the runs banked in " + bank.string() +
                           " were made by 0123456789ab: continue them with that binary (scripts/build-at.sh "
                           "0123456789ab out/bin/compress-demo)"),
            std::string::npos)
      << other.err;
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1) << other.err;
  EXPECT_EQ(run_command(script + " " + demo + " --runs long-runs-restore-test bank" + in_bank).exit_code, 0);
  // scripts/build-at.sh, which builds that binary, refuses what is not a commit before it builds anything.
  const std::string build_at = "bash " + shell_quote((kSource / "scripts" / "build-at.sh").string());
  const auto no_commit = run_command(build_at + " no-such-commit-here out/never");
  EXPECT_EQ(no_commit.exit_code, 2) << no_commit.err;
  EXPECT_NE(no_commit.err.find("'no-such-commit-here' is not a commit of this repository"), std::string::npos) << no_commit.err;
  EXPECT_EQ(run_command(build_at).exit_code, 2);
  EXPECT_FALSE(fs::exists(kSource / "out" / "never"));
  fs::remove_all(fresh);
  fs::remove_all(runs);
  fs::remove_all(bank);
}

// reproduce.sh --report-only --size-check PRESET=DIR adopts an ensemble run on
// its own (a paper-size check that takes hours) without running the main
// ensembles again: its small outputs go into docs/data, its command and the
// option into commands.txt (once, however often it is adopted), and the page
// shows it. Here the committed 500-disk 2d-hertz check is taken out of a
// scratch copy of the data and adopted back from a runs folder.
TEST(CommittedPage, ReproduceScriptAdoptsASizeCheck) {
  const fs::path root = scratch_dir("adopt-size-check");
  fs::create_directories(root / "docs");
  fs::create_directories(root / "scripts");
  fs::create_directories(root / "runs");
  fs::copy(kSource / "docs" / "data", root / "docs" / "data", fs::copy_options::recursive);
  fs::copy_file(kSource / "scripts" / "reproduce.sh", root / "scripts" / "reproduce.sh");
  const fs::path data = root / "docs" / "data";
  ASSERT_TRUE(fs::exists(data / "ens-2d-hertz-small" / "tables" / "transitions.csv"));
  fs::rename(data / "ens-2d-hertz-small", root / "runs" / "check");
  // A realization's CPU record is one of the small files adopted with it.
  std::ofstream(root / "runs" / "check" / "run-07" / "cpu.txt") << "# CPU seconds, wall seconds, how it ended\n1.5 2.0 complete\n";
  // The commands as if the check had never been part of them.
  {
    std::istringstream in(read_text(data / "commands.txt"));
    std::string line, out;
    const std::string opt = " --size-check 2d-hertz=runs/ens-2d-hertz-small";
    while (std::getline(in, line)) {
      if (line.find("--out-dir runs/ens-2d-hertz-small ") != std::string::npos) continue;
      if (const auto at = line.find(opt); at != std::string::npos) line.erase(at, opt.size());
      out += line + "\n";
    }
    std::ofstream(data / "commands.txt") << out;
  }
  const fs::path build_dir = fs::path(REPRO_REPORT).parent_path().parent_path().parent_path();
  const std::string script = "cd " + shell_quote(root.string()) + " && FORCENET_BUILD_DIR=" +
                             shell_quote(build_dir.string()) + " bash scripts/reproduce.sh --report-only ";
  for (int pass = 0; pass < 2; ++pass) {  // the second adoption changes nothing
    const auto r = run_command(script + "--size-check 2d-hertz=runs/check/");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(read_text(data / "ens-2d-hertz-small" / "tables" / "transitions.csv"),
            read_text(kSource / "docs" / "data" / "ens-2d-hertz-small" / "tables" / "transitions.csv"));
  EXPECT_EQ(read_text(data / "ens-2d-hertz-small" / "run-07" / "stages.csv"),
            read_text(kSource / "docs" / "data" / "ens-2d-hertz-small" / "run-07" / "stages.csv"));
  EXPECT_FALSE(fs::exists(data / "ens-2d-hertz-small" / "run-07" / "checkpoint.bin"));
  EXPECT_EQ(read_text(data / "ens-2d-hertz-small" / "run-07" / "cpu.txt"), read_text(root / "runs" / "check" / "run-07" / "cpu.txt"));
  const std::string commands = read_text(data / "commands.txt");
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = commands.find(what); at != std::string::npos; at = commands.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("compress-demo --preset 2d-hertz --size small --realizations 20 --analyze --out-dir runs/check   # "
                  "a size check, adopted"),
            1u)
      << commands;
  EXPECT_EQ(count(" --size-check 2d-hertz=runs/check"), 2u) << commands;  // on the adopted line's comment and the reproduce.sh line
  const auto last = commands.rfind("\nscripts/reproduce.sh ");
  ASSERT_NE(last, std::string::npos);
  EXPECT_NE(commands.find(" --size-check 2d-hertz=runs/check   # all of the above", last), std::string::npos) << commands;
  EXPECT_EQ(commands.find('\n', last + 1), commands.size() - 1) << "the reproduce.sh line must stay the last";
  const std::string page = read_text(root / "docs" / "reproduction.md");
  EXPECT_NE(page.find("--size-check 2d-hertz=docs/data/ens-2d-hertz-small"), std::string::npos);
  EXPECT_NE(page.find("With 2d-hertz at 500 particles (20 realizations)"), std::string::npos);

  // What cannot be adopted: one line, exit 2, nothing changed.
  const struct {
    std::string arg;
    const char* says;
  } bad[] = {
      {"3d-hertz=runs/check", "ensemble.txt says preset = 2d-hertz, not 3d-hertz"},
      {"2d-hertz=docs/data/ens-2d-hertz-paper", "is at the main ensemble's size (paper)"},
      {"2d-hertz=" + (root / "runs" / "check").string(), "give DIR relative to the repository's root"},
      {"2d-hertz=runs/none", "has no ensemble.txt or tables/transitions.csv"},
  };
  for (const auto& b : bad) {
    const auto r = run_command(script + "--size-check " + shell_quote(b.arg));
    EXPECT_NE(r.exit_code, 0) << b.arg;
    EXPECT_NE(r.err.find(b.says), std::string::npos) << b.arg << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << b.arg << ": " << r.err;
  }
  EXPECT_EQ(read_text(data / "commands.txt"), commands);

  // --cpu-samples: the adopted ensemble also gets its cost.csv
  // (apps/bench/realization_cost.sh), here with run-07's cpu.txt; an unreadable
  // sample file is one line and exit 2.
  fs::create_directories(root / "apps" / "bench");
  fs::copy_file(kSource / "apps" / "bench" / "realization_cost.sh", root / "apps" / "bench" / "realization_cost.sh");
  std::ofstream(root / "runs" / "samples.tsv") << "1798095248\t9305\truns/elsewhere/run-01\t36\tfresh\n";
  {
    const auto r = run_command(script + "--size-check 2d-hertz=runs/check --cpu-samples runs/samples.tsv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string cost = read_text(data / "ens-2d-hertz-small" / "cost.csv");
    EXPECT_EQ(cost.rfind("realization,stage_compression_steps,", 0), 0u) << cost;
    EXPECT_NE(cost.find("\n7,"), std::string::npos) << cost;
    EXPECT_NE(cost.find(",1.5,cpu.txt\n"), std::string::npos) << cost;
    const auto none = run_command(script + "--size-check 2d-hertz=runs/check --cpu-samples runs/none.tsv");
    EXPECT_EQ(none.exit_code, 2);
    EXPECT_NE(none.err.find("--cpu-samples runs/none.tsv: cannot read"), std::string::npos) << none.err;
    EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  }
  fs::remove_all(root);
}
