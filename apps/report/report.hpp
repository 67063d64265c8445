// repro-report: the reproduction report of the paper (docs/reproduction.md),
// generated from the ensemble tables of docs/ensembles.md. Every number in the
// report comes from those tables, except the paper's own values, which are
// labelled "paper" wherever they appear.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/io/csv_table.hpp"

namespace forcenet::report {

// One ensemble directory given as --system NAME=DIR. NAME is one of the
// presets 2d-hertz, 2d-linear, 3d-hertz.
struct SystemInput {
  std::string name;
  std::filesystem::path dir;
};

struct Options {
  std::vector<SystemInput> systems;
  std::filesystem::path out;                       // the markdown file
  std::optional<std::filesystem::path> figures_dir;  // default: OUT_DIR/figures/reproduction
  std::vector<std::string> commands;                // the commands that made the data, shown verbatim
  std::vector<std::string> figures;                 // figure names (DIR/figures/NAME.png)
  std::map<std::string, std::filesystem::path> capped;  // NAME -> the analysis under --mean-force-max F_max
  // The same presets run at another size (e.g. --size paper with fewer
  // realizations): their rho_J and contact numbers are set beside the main ones.
  std::vector<SystemInput> size_checks;
  // Ensembles run with the refinement of rho_J (compress-demo --refine-step,
  // DIR/tables/refine.csv): each refines the main system or size check of its
  // name with the same particle count.
  std::vector<SystemInput> refined;
  // The sensitivity study (docs/sensitivity.md): one 2d-hertz ensemble per
  // setting in DIR/SETTING, as apps/compress-demo/sensitivity.sh copies them.
  std::optional<std::filesystem::path> sensitivity;
  int bootstrap = 100;                              // replicates for the standard error of rho_J
  double max_figure_kb = 210;                       // larger PNGs are not copied (the report says so)
  // Draw the figures from each system's tables (forcenet::figures, gnuplot)
  // instead of copying DIR/figures/NAME.png: the page and its figures are then
  // a function of the tables alone, as for the committed data of docs/data.
  bool draw_figures = false;
  // Where options.commands came from (--commands-file), shown in the
  // regenerate command instead of the commands themselves.
  std::optional<std::filesystem::path> commands_file;
  std::size_t command_args = 0;  // how many of `commands` were given as --command (they come first)
  // Options given explicitly, so the regenerate command repeats them.
  bool figures_given = false, bootstrap_given = false, max_figure_kb_given = false;
};

// The commands of a --commands-file: one per line (comment lines too, shown as
// they are), blank lines skipped. Throws InputError when it cannot be read.
std::vector<std::string> read_commands_file(const std::filesystem::path& path);

// The figures copied by default, per system (docs/ensembles.md names them).
std::vector<std::string> default_figures();

// A table read once, with its columns parsed on first use.
class Table {
public:
  Table() = default;
  explicit Table(io::CsvTable table) : table_(std::move(table)) {}
  const io::CsvTable& csv() const noexcept { return table_; }
  std::size_t rows() const noexcept { return table_.row_count(); }
  bool has(const std::string& column) const noexcept { return table_.has_column(column); }
  // Every value of a column, NaN for empty fields; throws InputError naming the
  // file when the column is missing.
  const std::vector<double>& col(const std::string& column) const;
  double at(std::size_t row, const std::string& column) const { return col(column)[row]; }
  // NaN when the column is absent (for optional columns).
  double at_or_nan(std::size_t row, const std::string& column) const;
  const std::string& text(std::size_t row, const std::string& column) const { return table_.text(row, column); }

private:
  io::CsvTable table_;
  mutable std::map<std::string, std::vector<double>> cache_;
};

struct System {
  std::string name;
  std::filesystem::path dir;
  int dim = 2;
  std::string law;
  double particles = 0;
  double realizations = 0;
  Table stages, thresholds, pdf, transitions, diagram;
  std::map<std::string, std::string> ensemble;  // DIR/ensemble.txt, if present
  std::map<std::string, std::string> run;       // DIR/run-01/run.txt, if present
  std::string analysis_build;                   // DIR/tables/analysis.txt `build`: the analysing binary's, if recorded
  std::vector<Table> run_stages;                // DIR/run-rr/stages.csv of every realization present (rr order)
  std::vector<std::string> builds;              // run-rr/run.txt `build`, `resumed_build`: distinct, first seen first
  bool builds_missing = false;                  // some run.txt names no build (made before it recorded one)
  std::vector<std::size_t> order;               // stage rows sorted by rho
  std::vector<std::size_t> shown;               // rows of `order` with <F> (SI) <= F_max
  std::vector<double> f_th;                     // the distinct thresholds, ascending
  std::map<long, std::map<std::size_t, std::size_t>> threshold_row;  // stage -> (threshold index -> row)
  double rho_j = 0;
  double fmax_own = 0;                          // max over stages of mean_force_si
  // rho_J at the sub-stage resolution (--refined), where the page has it:
  // F1 and F3 are judged on it.
  std::optional<double> rho_j_refined;
  // The DEM's cost from the realizations' own files, summed over them: the
  // steps of the stages (run-rr/stages.csv) and of the refinement's sub-stages
  // (run-rr/refine.csv, where copied), the stages' own times (wall_seconds),
  // and the workers' CPU (run-rr/cpu.txt, where every realization has one).
  // What the realizations cost: their DEM steps (run-rr/stages.csv,
  // refine.csv), the stages' wall seconds, and the workers' measured CPU:
  // run-rr/cpu.txt with every process measured (cpu_runs), else DIR/cost.csv's
  // sampled CPU (apps/bench/cpu_sampler.sh samples that saw every process of the
  // realization, through apps/bench/realization_cost.sh; sampled_runs).
  // unmeasured_runs: realizations whose cpu.txt has a process not measured
  // (killed with its parent) and no sample in its place: left out.
  struct Cost {
    std::size_t runs = 0, refine_runs = 0, cpu_runs = 0, sampled_runs = 0, unmeasured_runs = 0;
    double stage_steps = 0, refine_steps = 0, stage_seconds = 0, cpu_seconds = 0, sampled_seconds = 0;
    bool stage_seconds_known = true;
    // The CPU the measured realizations ran on (run-rr/machine.txt `cpu`,
    // written when scripts/long-runs.sh banked them) and how many ran on each.
    std::map<std::string, std::size_t> machines;
    std::size_t measured_runs() const { return cpu_runs + sampled_runs; }
    // Measured CPU seconds per realization (NaN when none is measured).
    double measured_per_run() const;
  } cost;
  // Realizations the DEM stopped part-way whose completed stages the tables
  // hold (compress-demo --keep-stopped, DIR/tables/stopped.csv), with the
  // DEM's message from run-rr/progress.txt where it was copied.
  struct Stopped {
    int realization = 0, stages = 0, stopped_stage = 0;
    double rho = 0, stopped_target_rho = 0;
    std::string seed, cause, message;
  };
  std::vector<Stopped> stopped;
};

// An ensemble's refined rho_J (DIR/tables/refine.csv, docs/data/README.md):
// the probes' over the realizations they resolved, and the steps'.
struct RefinedRhoJ {
  std::string name;
  std::filesystem::path dir;
  double particles = 0, realizations = 0;   // of the ensemble (transitions.csv)
  double rho_max = 0;                       // its runs' last target (transitions.csv; NaN without the column)
  System::Cost cost;                        // of its own realizations (run-rr/stages.csv, refine.csv, cpu.txt, cost.csv)
  std::size_t rows = 0, refined = 0, unresolved = 0;  // realizations listed, with sub-stages, not jammed by the upper stage
  double step = 0;
  double bracket_lo = 0, bracket_hi = 0;    // the widest stage bracket
  double z_lo = 0, z_hi = 0;                // mean Z_all at the stage brackets' ends
  double mean = 0, se = 0, sd = 0, min = 0, max = 0;
  double width = 0;                         // mean refined_hi - refined_lo
  std::vector<double> rho_j;                // per realization (resolved ones), in file order
  // The steps (sub-stages one after the other, a finer protocol): how many
  // jammed within a stage spacing past the bracket, their rho_J, and the
  // largest rho a step reached still unjammed (NaN when every one jammed).
  std::size_t fine_jammed = 0;
  double fine_mean = 0, fine_se = 0, fine_sd = 0, fine_unjammed_max = 0;
};
// Reads DIR/tables/refine.csv and DIR/tables/transitions.csv; throws
// InputError naming the file when a table or column is missing, a value is
// not a number, the preset is not NAME, or no realization is resolved.
RefinedRhoJ load_refined(const SystemInput& input);

// "key = value" lines (run.txt, ensemble.txt); "key: value" and "key value"
// are accepted too, '#' starts a comment line, the first of a key wins. An
// unreadable file gives an empty map.
std::map<std::string, std::string> read_key_values(const std::filesystem::path& path);

// The builds a run.txt names (`build = ID` and `resumed_build = ID at stage N`,
// docs/ensembles.md), in file order; sets `missing` when it names none.
std::vector<std::string> run_builds(const std::filesystem::path& run_txt, bool& missing);

// Appends the ids of `more` not yet in `into`, keeping first-seen order.
void merge_builds(std::vector<std::string>& into, const std::vector<std::string>& more);
// The realization number of a run-rr folder (0 when its name has none).
int realization_of(const std::filesystem::path& run);

// Reads DIR/tables/*.csv (every table of docs/ensembles.md is required) and
// the optional text files. Throws InputError naming the file on bad input.
System load_system(const SystemInput& input);

// Shows the stages up to the paper's largest rho of the system's preset (the
// findings' range): sets `shown` from `order`.
void show_paper_range(System& s);

// The paper's rule (Sec. III): F_max = min over systems of max over rho of <F>.
double compute_fmax(const std::vector<System>& systems);

// Marks the stages shown under F_max (System::shown).
void apply_fmax(std::vector<System>& systems, double fmax);

// The whole report; copies the figures into the figures directory as a side
// effect (atomically, one file at a time).
std::string build_report(std::vector<System>& systems, const Options& options, double fmax);

}  // namespace forcenet::report
