// repro-report on synthetic ensemble tables (docs/ensembles.md) built here
// with known answers: a set where every criterion holds, sets where one
// fails, the F_max rule, a missing table, determinism, figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "forcenet/io/atomic_file.hpp"
#include "findings.hpp"
#include "forcenet/io/csv_table.hpp"
#include "report.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using forcenet::io::CsvTable;
using forcenet::io::csv_number;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

// The knobs of one synthetic system. The defaults of make_*() below give a set
// where every criterion of the report holds.
struct Synth {
  std::string name, law;
  int dim = 2;
  double rho_start = 0.70, rho_j = 0.80;
  int stages = 11;
  double force_max_si = 1.0;     // mean_force_si at the last stage
  double z_low = 1.0, z_high = 4.0;
  double b1_below = 0, b1_top = 0.3;
  double b1_below_from = 0;      // b1_below only at the stages below jamming with rho >= this
  double ridge = 0.05;           // B0/N ridge height at F_th < 0.5
  double ridge_shift = 0;        // the ridge's centre is rho_J + this
  bool weak_peak = false, strong_peak = false;
  double weak_height = 0.1;      // of the weak-bin peak, over 0.01 away from it
  double pdf_sd = 0.3;
  double sp_below = 1.0, sp_mid = 1.2;
  double s_plain_below = -1;     // S_plain_N below jamming; negative: the default sn / 2
  double nper_near = 0.9, nper_high = 0.6;
  double perc_shift = -0.005;    // the stages with rho - rho_J above this percolate
  double tp_scale = 1.0;
  double s_peak_fth = 1.5;
  bool flag_b2_grows = false;
  int particles = 500;
  double phi_c_offset = 0;        // stages.csv phi_c (the per-realization mean) minus the pooled Z/(k2 - Z)
  // thresholds.csv with the other readings of the rattler rule: Sp_iterated
  // 0 everywhere (every cluster peels away), Sp_per_threshold 0.9 Sp,
  // Sp_without_pairs this value.
  bool readings = false;
  double sp_without_pairs = 1.0;
};

Synth make_hertz2d() {
  Synth s;
  s.name = "2d-hertz";
  s.law = "hertz";
  s.weak_peak = true;
  s.pdf_sd = 0.45;
  return s;
}

Synth make_linear2d() {
  Synth s;
  s.name = "2d-linear";
  s.law = "linear";
  s.force_max_si = 1.5;
  s.ridge = 0.01;
  s.strong_peak = true;
  s.pdf_sd = 0.3;
  s.sp_below = 1.05;
  s.sp_mid = 1.4;
  s.s_peak_fth = 1.2;
  return s;
}

Synth make_hertz3d() {
  Synth s;
  s.name = "3d-hertz";
  s.law = "hertz";
  s.dim = 3;
  s.rho_start = 0.45;
  s.rho_j = 0.55;
  s.force_max_si = 1.2;
  s.z_high = 7;
  s.b1_top = 0.5;
  s.ridge = 0.02;
  s.weak_peak = true;
  s.pdf_sd = 0.6;
  s.nper_near = 0.2;
  s.nper_high = 0.05;
  s.tp_scale = 3.0;
  s.s_peak_fth = 2.0;
  return s;
}

std::string num(double x) { return csv_number(x); }

void write_table(const fs::path& path, const CsvTable& t) {
  forcenet::io::write_file_atomically(path, [&](std::ostream& o) { t.write(o); });
}

double step(double x) { return 0.5 * (1 + std::tanh(x / 0.01)); }
double bump(double x) { return std::exp(-(x / 0.015) * (x / 0.015)); }

// Writes DIR/tables/*.csv, DIR/ensemble.txt and DIR/run-01/run.txt.
void write_system(const fs::path& dir, const Synth& s) {
  fs::create_directories(dir / "tables");
  fs::create_directories(dir / "run-01");
  const bool d3 = s.dim == 3;
  std::vector<double> rho(s.stages);
  for (int k = 0; k < s.stages; ++k) rho[k] = s.rho_start + 0.02 * k;
  const double span = rho.back() - rho.front();

  CsvTable stages({"stage", "target_rho", "rho", "rho_se", "realizations", "Z", "Z_se", "k2", "k2_se", "phi_c",
                   "phi_c_se", "mean_force", "mean_force_se", "mean_force_si", "pressure", "pressure_se",
                   "rattler_fraction", "B0_N", "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se", "B2_skel_N",
                   "B2_skel_N_se", "TP0_N", "TP0_N_se", "TP1_N", "TP1_N_se", "TP2_N", "TP2_N_se", "TP2_skel_N",
                   "rough_N", "rough_N_se", "weak_N", "weak_N_se", "medium_N", "medium_N_se", "strong_N", "strong_N_se",
                   "percolating_share", "Nper_N", "Nper_N_se", "pdf_above_share", "in_range"});
  std::vector<std::string> thr_columns{"stage", "rho", "F_th", "B0_N", "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se",
                                       "S_N", "S_N_se", "S_plain_N", "S_plain_N_se", "percolating_share", "Nper_N",
                                       "Nper_N_se", "Nper_all_N", "Sp", "Sp_se", "Sp_nonzero", "in_range"};
  if (s.readings)
    for (const char* c : {"Sp_iterated", "Sp_per_threshold", "Sp_without_pairs"}) thr_columns.push_back(c);
  CsvTable thr(thr_columns);
  CsvTable pdf({"stage", "rho", "f_lo", "f_hi", "f_mid", "density", "density_se", "in_range"});
  for (int k = 0; k < s.stages; ++k) {
    const double x = rho[k] - s.rho_j;
    const double z = s.z_low + (s.z_high - s.z_low) * step(x);
    const double k2 = z * z + 0.5;
    const double f_si = s.force_max_si * ((rho[k] - rho.front()) / span) * ((rho[k] - rho.front()) / span);
    const double b0 = 0.01 + s.ridge * bump(x - s.ridge_shift);
    const double b1 = x < 0 ? (rho[k] >= s.b1_below_from - 1e-12 ? s.b1_below : 0) : s.b1_top * (1 - std::exp(-x / 0.03));
    const double skel = x < 0 ? 0 : 0.1 * x;
    const double flag = s.flag_b2_grows && x > 0 ? 0.05 * x : 0;
    const double tp = s.tp_scale * step(x);
    const double weak = s.weak_peak ? 0.01 + s.weak_height * bump(x) : 0.1 * step(x);
    const double strong = s.strong_peak ? 0.01 + 0.1 * bump(x) : 0.1 * step(x);
    const bool perc = x > s.perc_shift;
    const std::string st = std::to_string(k + 1);
    stages.add_row({st, num(rho[k]), num(rho[k]), "0.0001", "4", num(z), "0.05", num(k2), "0.1",
                    num(z / (k2 - z) + s.phi_c_offset), "0.01", num(f_si * 100), "0.1", num(f_si), "1", "0.1", "0.05", num(b0),
                    "0.002", num(b1), "0.001", d3 ? num(flag) : "", d3 ? "0.0001" : "", d3 ? num(skel) : "",
                    d3 ? "0.0001" : "", num(tp), "0.01", num(tp), "0.01", d3 ? num(flag) : "", d3 ? "0.0001" : "",
                    d3 ? num(skel) : "", "0.02", "0.001", num(weak), "0.001", "0.05", "0.001", num(strong), "0.001",
                    perc ? "1" : "0", perc ? num(s.nper_near) : "", perc ? "0.01" : "", "0", "1"});
    for (int j = 0; j <= 30; ++j) {
      const double f = 0.1 * j;
      const double b0f = f < 0.5 - 1e-9 ? b0 : 0.05;
      const double sn = x > 0 ? 0.05 * std::exp(-(f - s.s_peak_fth) * (f - s.s_peak_fth) / 0.02) : 0.001;
      const bool percf = perc && (f <= 2 + 1e-9 || s.nper_high > 0);
      const double nper = f <= 2 + 1e-9 ? s.nper_near : s.nper_high;
      double sp = 1.1;
      if (x < 0)
        sp = s.sp_below;
      else if (f >= 0.5 - 1e-9 && f <= 1.5 + 1e-9)
        sp = s.sp_mid;
      else if (f > 2 + 1e-9)
        sp = 1.0;
      std::vector<std::string> row{st, num(rho[k]), num(f), num(b0f), "0.002", num(b1), "0.001", d3 ? num(flag) : "",
                   d3 ? "0.0001" : "", num(sn), "0.001", num(x < 0 && s.s_plain_below >= 0 ? s.s_plain_below : sn / 2), "0.001", percf ? "1" : "0",
                   percf ? num(nper) : "", percf ? "0.01" : "", percf ? num(nper) : "0", num(sp), "0.01", "4", "1"};
      if (s.readings)
        for (double v : {0.0, 0.9 * sp, s.sp_without_pairs}) row.push_back(num(v));
      thr.add_row(std::move(row));
    }
    double norm = 0;
    std::vector<double> dens(60);
    for (int b = 0; b < 60; ++b) {
      const double m = 0.1 * b + 0.05;
      dens[b] = std::exp(-(m - 1) * (m - 1) / (2 * s.pdf_sd * s.pdf_sd));
      norm += dens[b] * 0.1;
    }
    for (int b = 0; b < 60; ++b)
      pdf.add_row({st, num(rho[k]), num(0.1 * b), num(0.1 * b + 0.1), num(0.1 * b + 0.05), num(dens[b] / norm),
                   "0.001", "1"});
  }
  CsvTable tr({"preset", "dim", "law", "particles", "realizations", "stages", "rho_J", "rho_J_width", "rho_J_base",
               "rho_J_amplitude", "rho_J_rms", "rho_J_bracketed", "rho_p_first", "rho_p_stable", "Z_at_rho_J",
               "phi_c_at_rho_J", "rho_max", "mean_force_max_si", "mean_force_cap_si", "rho_shown_max",
               "example_realization", "example_stage", "example_rho", "cpu_seconds", "wall_seconds"});
  const double zj = 0.5 * (s.z_low + s.z_high);
  tr.add_row({s.name, std::to_string(s.dim), s.law, std::to_string(s.particles), "4", std::to_string(s.stages), num(s.rho_j), "0.01",
              num(0.5 * (s.z_low + s.z_high)), num(0.5 * (s.z_high - s.z_low)), "0.01", "1", num(s.rho_j),
              num(s.rho_j), num(zj), num(zj / (zj * zj + 0.5 - zj) + s.phi_c_offset), num(rho.back()), num(s.force_max_si), "",
              num(rho.back()), "1", "6", num(s.rho_j), "400", "120"});
  CsvTable diag({"birth", "death", "lifespan", "bin"});
  diag.add_row({"3", "1", "2", "strong"});
  diag.add_row({"0.5", "0", "0.5", "weak"});
  write_table(dir / "tables" / "stages.csv", stages);
  write_table(dir / "tables" / "thresholds.csv", thr);
  write_table(dir / "tables" / "pdf.csv", pdf);
  write_table(dir / "tables" / "transitions.csv", tr);
  write_table(dir / "tables" / "diagram_example.csv", diag);
  std::ofstream(dir / "ensemble.txt") << "preset = " << s.name << "\nsize = small\nrealizations = 4\nseed = 1\n";
  std::ofstream(dir / "run-01" / "run.txt") << "preset = " << s.name << "\nintegrator = verlet\ndt = 0.02\nrule = "
                                               "attractive\nmu = 0.5\ndamping_limit = 0.2\ncount = "
                                            << s.particles << "\nbox_side = "
                                            << (s.dim == 2 ? 25 : 10) << "\nrelax_window = 20000\ngamma_n = 139\n";
}

struct Set {
  fs::path root;
  std::string args;
};

// The scratch directories of this process, removed at exit when every test passed
// (kept for a look otherwise).
std::vector<fs::path> g_scratch;
class ScratchCleaner : public ::testing::Environment {
public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->failed_test_count() > 0) return;
    std::error_code ec;
    for (const auto& d : g_scratch) fs::remove_all(d, ec);
  }
};
[[maybe_unused]] ::testing::Environment* const g_cleaner = ::testing::AddGlobalTestEnvironment(new ScratchCleaner);

Set write_set(const std::string& tag, const Synth& h, const Synth& l, const Synth& d) {
  Set set;
  set.root = scratch_dir("repro-report-" + tag);
  g_scratch.push_back(set.root);
  write_system(set.root / "h", h);
  write_system(set.root / "l", l);
  write_system(set.root / "d", d);
  set.args = " --bootstrap 20 --system 2d-hertz=" + shell_quote((set.root / "h").string()) +
             " --system 2d-linear=" + shell_quote((set.root / "l").string()) +
             " --system 3d-hertz=" + shell_quote((set.root / "d").string());
  return set;
}

std::string run_report(const Set& set, std::string* err = nullptr, int* code = nullptr) {
  const fs::path out = set.root / "docs" / "reproduction.md";
  fs::create_directories(out.parent_path());
  const auto r = run_command(std::string(REPRO_REPORT) + set.args + " --out " + shell_quote(out.string()));
  if (err) *err = r.err;
  if (code) *code = r.exit_code;
  if (r.exit_code != 0) return {};
  return read_text(out);
}

// The verdict line of finding ID ("### ID. title — verdict").
std::string verdict_of(const std::string& report, const std::string& id) {
  const auto at = report.find("### " + id + ". ");
  if (at == std::string::npos) return "<no " + id + ">";
  const auto end = report.find('\n', at);
  const std::string line = report.substr(at, end - at);
  const auto dash = line.rfind("— ");
  return line.substr(dash + std::string("— ").size());
}

const std::vector<std::string> kAll = {"F1", "F2", "F3",  "F4",  "F5",  "F6",  "F7", "F8",
                                       "F9", "F10", "F11", "F12", "F13", "F14", "F15"};

}  // namespace

TEST(ReproReport, EveryCriterionHoldsOnTheDesignedSet) {
  const Set set = write_set("holds", make_hertz2d(), make_linear2d(), make_hertz3d());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  for (const auto& id : kAll) EXPECT_EQ(verdict_of(md, id), "holds") << id;
  EXPECT_NE(md.find("the 2-skeleton matches the paper's statement, the flag complex does not"), std::string::npos);
  EXPECT_NE(md.find("Summary (the paper's ρ range): 15 hold, 0 do not hold, 0 are not measurable"), std::string::npos);
  // Paper values appear labelled.
  EXPECT_NE(md.find("| 2d-hertz | ρ_J | 0.800"), std::string::npos);
  EXPECT_NE(md.find("| 0.842 |"), std::string::npos);
  EXPECT_EQ(md.find("nan"), std::string::npos);
}

TEST(ReproReport, LoopsBelowJammingFailF1) {
  Synth l = make_linear2d();
  l.b1_below = 0.02;
  const Set set = write_set("b1", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F1"), "does not hold");
  EXPECT_EQ(verdict_of(md, "F3"), "holds");
  // The measured reason: which stages below have loops (all five of 0.70 .. 0.78).
  EXPECT_NE(md.find("2d-linear: B1/N reaches 0.005 at 5 of its 5 stages below, from ρ = 0.700, 0.100 under ρ_J = "
                    "0.800; so the loops are in the last 5 stages before ρ_J, every one of them."),
            std::string::npos);
}

TEST(ReproReport, LoopsOnlyAtTheLastStageBelowAreNamedSo) {
  Synth l = make_linear2d();
  l.b1_below = 0.02;
  l.b1_below_from = 0.775;  // loops at rho = 0.78 only, 0.02 under rho_J
  const Set set = write_set("b1-last", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F1"), "does not hold");
  EXPECT_NE(md.find("2d-linear: B1/N reaches 0.005 at 1 of its 5 stages below, from ρ = 0.780, 0.020 under ρ_J = "
                    "0.800 (at the stage before, ρ = 0.760, it is 0.0000); so the loops are in the last stage before ρ_J."),
            std::string::npos);
}

TEST(ReproReport, RidgeOneStageOffTheWindowIsNamedSo) {
  Synth h = make_hertz2d();
  h.ridge_shift = -0.04;  // the B0/N maximum at rho = 0.76, 0.04 from rho_J: 0.01 outside the +-0.03 window
  const Set set = write_set("ridge-off", h, make_linear2d(), make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F3"), "does not hold");
  EXPECT_NE(md.find("2d-hertz has a ridge at 0 of 5 thresholds: at F_th = 0.00 the maximum is at ρ = 0.760, 0.040 from "
                    "ρ_J = 0.800 (the window is ±0.03)"),
            std::string::npos);
  EXPECT_NE(md.find("lie outside the window around ρ_J by 0.010 at most, less than the stage spacing"), std::string::npos);
}

TEST(ReproReport, LinearRidgeAsLargeAsNonlinearFailsF3) {
  Synth l = make_linear2d();
  l.ridge = 0.05;
  const Set set = write_set("ridge", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F3"), "does not hold");
  EXPECT_NE(md.find("The linear ridge is 1.00 of the 2d-hertz one, not under 0.50."), std::string::npos);
}

TEST(ReproReport, StrongPeakInNonlinearFailsF10AndNoWeakPeakFailsF11) {
  Synth h = make_hertz2d();
  h.strong_peak = true;
  h.weak_peak = false;
  const Set set = write_set("bins", h, make_linear2d(), make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F10"), "does not hold");
  EXPECT_EQ(verdict_of(md, "F11"), "does not hold");
  EXPECT_NE(md.find("2d-hertz has no weak-bin peak: its value near jamming is"), std::string::npos);
  EXPECT_EQ(verdict_of(md, "F1"), "holds");
}

TEST(ReproReport, SmallerLinearWeakPeakIsAMatterOfDegree) {
  Synth l = make_linear2d();
  l.weak_peak = true;
  l.weak_height = 0.03;  // a peak (4 times the level beyond jamming), smaller than the nonlinear ones (11 times)
  const Set set = write_set("weak-degree", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F11"), "does not hold");
  EXPECT_NE(md.find("2d-linear has a weak-bin peak too,"), std::string::npos);
  EXPECT_NE(md.find("the linear peak is the smallest, so the paper's contrast is there as a matter of degree"),
            std::string::npos);
}

TEST(ReproReport, PercolatingClusterOfEveryContactIsNamedSo) {
  // N_per/N = 1 - the rattler fraction (0.05) at every percolating stage near rho_J: F7 fails, and the reason
  // says the percolating cluster is every particle with a contact.
  Synth h = make_hertz2d(), l = make_linear2d(), d = make_hertz3d();
  h.nper_near = l.nper_near = d.nper_near = 0.95;
  const Set set = write_set("nper-whole", h, l, d);
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F7"), "does not hold");
  EXPECT_NE(md.find("At 6 of the 6 stages within ±0.03 of ρ_J where every realization percolates (the three "
                    "systems), N_per/N equals 1 − the rattler fraction within 0.005"),
            std::string::npos);
  EXPECT_NE(md.find("their contact network is one piece"), std::string::npos);
}

TEST(ReproReport, WiderLinearPdfFailsF9) {
  Synth l = make_linear2d();
  l.pdf_sd = 0.5;
  const Set set = write_set("pdf", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F9"), "does not hold");
  // The measured cause: which width is not above which, at which rho.
  EXPECT_NE(md.find("Likely reason: 2d-hertz's sd of F/⟨F⟩ ("), std::string::npos) << md;
  EXPECT_NE(md.find(") by twice the combined standard error ("), std::string::npos);
  EXPECT_NE(md.find(". Each PDF is taken at its system's largest shown ρ, which the range rule sets"), std::string::npos);
}

TEST(ReproReport, SpAndPercolationCriteriaFail) {
  Synth l = make_linear2d();
  l.sp_mid = 1.1;  // below the nonlinear 1.2
  Synth d = make_hertz3d();
  d.nper_near = 0.9;
  d.nper_high = 0;  // never percolates above 2<F>
  Synth h = make_hertz2d();
  h.sp_below = 0.6;  // short open paths below jamming: clusters of 2.5 particles on average
  h.s_plain_below = 2.5 / 500;
  const Set set = write_set("sp", h, l, d);
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F4"), "does not hold");
  EXPECT_NE(md.find("short paths of two or three particles"), std::string::npos);
  // The measured reason: open paths of 2.5 particles have S_p = 1 - 1/2.5 = 0.6, what the table says.
  EXPECT_NE(md.find("| 0.00 | 2.50 | 0.600 |"), std::string::npos);
  EXPECT_NE(md.find("Measured: 2d-hertz ⟨s⟩ = 2.50 particles, 1 − 1/⟨s⟩ = 0.600 against S_p = 0.600 (open paths of the "
                    "measured size)"),
            std::string::npos);
  EXPECT_EQ(verdict_of(md, "F6"), "does not hold");
  EXPECT_EQ(verdict_of(md, "F7"), "does not hold");
  EXPECT_EQ(verdict_of(md, "F8"), "not measurable here");
}

// A finding that fails names what the tables measured, not a guess about
// small boxes: F2, F8, F12, F13 and F14 on a 3D system made to miss each.
TEST(ReproReport, FailingFindingsNameTheirMeasuredCause) {
  Synth d = make_hertz3d();
  d.b1_top = 0.2;        // F2: B1/N at the top below the 2D systems' 0.3
  d.nper_high = 0.9;     // F8: a large percolating cluster above 2<F>
  d.tp_scale = 0.5;      // F12: a smaller rise of TP0/N and TP1/N
  d.perc_shift = -0.025; // F13: spanning from the stage at rho_J - 0.02
  d.s_peak_fth = 1.0;    // F14: the largest <S>/N at a lower threshold
  const std::string md = run_report(write_set("causes", make_hertz2d(), make_linear2d(), d));
  for (const char* f : {"F2", "F8", "F12", "F13", "F14"}) EXPECT_EQ(verdict_of(md, f), "does not hold") << f;
  for (const char* want :
       {"B1/N of 3d-hertz at its largest shown ρ (0.1929 at ρ = 0.650) is not above 2d-hertz's 0.2893 at ρ = 0.900 "
        "(difference -0.0964, twice the combined standard error 0.0028) nor 2d-linear's ",
        "by the margin: each system is compared at its own largest shown ρ, which the range rule sets.",
        "3d-hertz's percolating cluster at F_th > 2 holds 0.900 of the spheres on average over ",
        ": not below 0.50, and not below half of 2d-hertz's 0.600, and not below half of 2d-linear's 0.600.",
        "dTP0/N/dρ of 3d-hertz (8.18) is not above 2d-hertz's (16.36) nor 2d-linear's (16.36); dTP1/N/dρ of 3d-hertz "
        "(8.18) is not above 2d-hertz's (16.36) nor 2d-linear's (16.36).",
        "The tanh width of Z_all (transitions.csv `rho_J_width`) is 0.010 in 3d-hertz, 0.010 in 2d-hertz and 0.010 in "
        "2d-linear: the 3D jump is not the widest, so the smaller slope is in the rise itself.",
        "the network spans the box before ρ_J: 3d-hertz at ρ = 0.530 (0.020 under ρ_J = 0.550, 100 % of its "
        "realizations percolating). A spanning path needs few contacts",
        "the largest ⟨S⟩/N of 3d-hertz beyond jamming lies at F_th = 1.00, not above 2d-hertz's 1.50 and 2d-linear's "
        "1.20"})
    EXPECT_NE(md.find(want), std::string::npos) << want;
  for (const char* old : {"small box", "500-sphere", "tanh fit between stages"})
    EXPECT_EQ(md.find(old), std::string::npos) << old;
}

TEST(ReproReport, SpReadingsOfTheRattlerRuleAreWeighed) {
  // Short open paths fail F4 under today's rule; left without their
  // two-particle clusters, both 2D systems are at 1.
  Synth h = make_hertz2d();
  h.sp_below = 0.6;
  h.s_plain_below = 2.5 / 500;
  h.readings = true;
  Synth l = make_linear2d();
  l.readings = true;
  Synth d = make_hertz3d();
  d.readings = true;
  const std::string md = run_report(write_set("readings", h, l, d));
  EXPECT_EQ(verdict_of(md, "F4"), "does not hold");
  EXPECT_NE(md.find("mean S_p over the same entries where it is not 0: 2d-hertz rattlers removed until none is left no "
                    "value, rattlers decided at each F_th 0.540 ("),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Within 1 ± 0.10 in every system: two-particle clusters left out"), std::string::npos);
  // A system without the columns (older data) is named; with none the sentence is not there.
  h.readings = false;
  const std::string mixed = run_report(write_set("some-readings", h, l, d));
  EXPECT_NE(mixed.find("(2d-hertz: not in its data, which predate these columns). Within 1 ± 0.10 in every system "
                       "that has them: rattlers decided at each F_th; two-particle clusters left out"),
            std::string::npos)
      << mixed;
  const std::string plain = run_report(write_set("no-readings", h, make_linear2d(), make_hertz3d()));
  EXPECT_EQ(plain.find("other readings of the rattler rule"), std::string::npos);
}

TEST(ReproReport, GrowingFlagB2MatchesToo) {
  Synth d = make_hertz3d();
  d.flag_b2_grows = true;
  const Set set = write_set("b2", make_hertz2d(), make_linear2d(), d);
  const std::string md = run_report(set);
  EXPECT_NE(md.find("for B2, both complexes match the paper's statement"), std::string::npos);
}

TEST(ReproReport, FmaxIsTheSmallestMaximumAndCutsTheOthers) {
  const Set set = write_set("fmax", make_hertz2d(), make_linear2d(), make_hertz3d());
  const auto r = run_command(std::string(REPRO_REPORT) + set.args + " --print-fmax");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "1\n");  // 2d-hertz's maximum, the smallest of 1, 1.5, 1.2
  const std::string md = run_report(set);
  // 2d-linear: 1.5 (rho - 0.70)^2 / 0.2^2 <= 1 up to rho = 0.863, so the last shown stage is 0.860;
  // 3d-hertz: 1.2 (rho - 0.45)^2 / 0.2^2 <= 1 up to 0.633, so 0.630.
  EXPECT_NE(md.find("| 2d-linear | 1.5 | 0.860 | 9 of 11 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 3d-hertz | 1.2 | 0.630 | 10 of 11 |"), std::string::npos);
  EXPECT_NE(md.find("| 2d-hertz | 1 | 0.900 | 11 of 11 |"), std::string::npos);
  EXPECT_NE(md.find("--mean-force-max 1`"), std::string::npos);  // no cap in the tables: says how to apply it
  // Small systems: shorter windows, and the small box's early 3D jamming.
  EXPECT_NE(md.find("; the small presets use shorter windows (below)."), std::string::npos);
  EXPECT_NE(md.find("- **3D jamming.** Frictional spheres in a small walled box jam earlier than the paper's 3D system"),
            std::string::npos);
  // 2d-linear's last stage (0.900) is past the paper's 0.890; the others end at the paper's rho_max.
  EXPECT_NE(md.find("Our runs go on past the paper's largest ρ (`2d-linear` to 0.900 (the rule: 0.860; the paper: "
                    "0.890); `2d-hertz`, `3d-hertz` end at the paper's), so the rule, not where a run stops, decides "
                    "how far each system is shown under it; a rule that cuts"),
            std::string::npos)
      << md;
  {
    Synth l = make_linear2d();
    l.stages = 10;  // to 0.880: every run ends within the paper's range
    const std::string at = run_report(write_set("fmax-at", make_hertz2d(), l, make_hertz3d()));
    EXPECT_NE(at.find("Our runs end at the paper's largest ρ of each system (the presets' last stage), so the ρ range "
                      "the paper shows is our whole run and the rule can only cut a system earlier; a rule that cuts"),
              std::string::npos)
        << at;
    EXPECT_EQ(at.find("Our runs go on past"), std::string::npos);
  }

  // A capped analysis of 2d-hertz with the same cap: the table says so. 3d-hertz's is missing: an error.
  fs::create_directories(set.root / "hc" / "tables");
  CsvTable t = forcenet::io::read_csv_table(set.root / "h" / "tables" / "transitions.csv");
  CsvTable capped(t.columns());
  std::vector<std::string> row;
  for (std::size_t k = 0; k < t.columns().size(); ++k)
    row.push_back(t.columns()[k] == "mean_force_cap_si" ? "1" : t.text(0, k));
  capped.add_row(row);
  write_table(set.root / "hc" / "tables" / "transitions.csv", capped);
  const fs::path out = set.root / "docs" / "capped.md";
  auto r2 = run_command(std::string(REPRO_REPORT) + set.args + " --capped 2d-hertz=" +
                        shell_quote((set.root / "hc").string()) + " --out " + shell_quote(out.string()));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(read_text(out).find("| 1 (capped analysis) |"), std::string::npos);
  r2 = run_command(std::string(REPRO_REPORT) + set.args + " --capped 3d-hertz=" +
                   shell_quote((set.root / "nowhere").string()) + " --out " + shell_quote(out.string()));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("nowhere/tables/transitions.csv"), std::string::npos) << r2.err;
}

TEST(ReproReport, VerdictsUnderFmaxAreShownBesideThePapersRange) {
  Synth l = make_linear2d();
  l.force_max_si = 100;  // F_max = 1 (2d-hertz) then cuts 2d-linear at rho <= 0.72, before its jamming
  const Set set = write_set("ranges", make_hertz2d(), l, make_hertz3d());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F6"), "holds");
  EXPECT_NE(md.find("S_p larger for linear than nonlinear near average thresholds, beyond jamming (2D) | **holds** | "
                    "not measurable here |"),
            std::string::npos);
  EXPECT_NE(md.find("| 2d-linear | 100 | 0.720 | 2 of 11 |"), std::string::npos);
}

TEST(ReproReport, FmaxRuleInTheLibrary) {
  const Set set = write_set("fmaxlib", make_hertz2d(), make_linear2d(), make_hertz3d());
  std::vector<forcenet::report::System> systems;
  systems.push_back(forcenet::report::load_system({"2d-hertz", set.root / "h"}));
  systems.push_back(forcenet::report::load_system({"2d-linear", set.root / "l"}));
  const double f = forcenet::report::compute_fmax(systems);
  EXPECT_DOUBLE_EQ(f, 1.0);
  forcenet::report::apply_fmax(systems, 0.25);  // (rho - 0.7)/0.2 <= 0.5 (hertz), <= 0.408 (linear)
  EXPECT_EQ(systems[0].shown.size(), 6u);
  EXPECT_EQ(systems[1].shown.size(), 5u);
}

TEST(ReproReport, MissingTableIsAOneLineErrorAndWritesNothing) {
  const Set set = write_set("missing", make_hertz2d(), make_linear2d(), make_hertz3d());
  fs::remove(set.root / "d" / "tables" / "pdf.csv");
  std::string err;
  int code = -1;
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find((set.root / "d" / "tables" / "pdf.csv").string()), std::string::npos) << err;
  EXPECT_EQ(err.rfind("repro-report: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(set.root / "docs" / "reproduction.md"));
}

TEST(ReproReport, WrongPresetOrNameIsRejected) {
  const Set set = write_set("names", make_hertz2d(), make_linear2d(), make_hertz3d());
  auto r = run_command(std::string(REPRO_REPORT) + " --system 2d-linear=" + shell_quote((set.root / "h").string()) +
                       " --print-fmax");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("preset '2d-hertz'"), std::string::npos) << r.err;
  r = run_command(std::string(REPRO_REPORT) + " --system 4d-hertz=" + shell_quote((set.root / "h").string()) +
                  " --print-fmax");
  EXPECT_EQ(r.exit_code, 2);
  r = run_command(std::string(REPRO_REPORT) + " --system 2d-hertz --print-fmax");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(ReproReport, MissingSystemMakesItsComparisonsUnmeasurable) {
  const Set set = write_set("two", make_hertz2d(), make_linear2d(), make_hertz3d());
  const fs::path out = set.root / "two.md";
  const auto r = run_command(std::string(REPRO_REPORT) + " --bootstrap 20 --system 2d-hertz=" +
                             shell_quote((set.root / "h").string()) + " --system 2d-linear=" +
                             shell_quote((set.root / "l").string()) + " --out " + shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text(out);
  EXPECT_EQ(verdict_of(md, "F1"), "holds");
  EXPECT_EQ(verdict_of(md, "F6"), "holds");
  EXPECT_EQ(verdict_of(md, "F2"), "not measurable here");
  EXPECT_NE(md.find("No 3D system"), std::string::npos);
}

TEST(ReproReport, SameTablesSameBytesAndFiguresCopied) {
  Set set = write_set("det", make_hertz2d(), make_linear2d(), make_hertz3d());
  set.args += " --max-figure-kb 2";
  fs::create_directories(set.root / "h" / "figures");
  std::ofstream(set.root / "h" / "figures" / "z-rho.png", std::ios::binary) << "not really a PNG";
  std::ofstream(set.root / "h" / "figures" / "fig06-b0.png", std::ios::binary) << std::string(3000, 'x');
  const std::string a = run_report(set);
  const std::string b = run_report(set);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  const fs::path copied = set.root / "docs" / "figures" / "reproduction" / "2d-hertz-z-rho.png";
  ASSERT_TRUE(fs::exists(copied));
  EXPECT_EQ(read_text(copied), "not really a PNG");
  EXPECT_NE(a.find("](figures/reproduction/2d-hertz-z-rho.png)"), std::string::npos);
  EXPECT_NE(a.find("Missing figures"), std::string::npos);
  EXPECT_NE(a.find((set.root / "l" / "figures" / "z-rho.png").string()), std::string::npos);
  EXPECT_FALSE(fs::exists(set.root / "docs" / "figures" / "reproduction" / "2d-hertz-fig06-b0.png"));
  EXPECT_NE(a.find("Figures larger than 2 kB (not copied): `" + (set.root / "h" / "figures" / "fig06-b0.png").string() +
                   "` (3 kB)"),
            std::string::npos);
}

TEST(ReproReport, SizeCheckSetsAnotherSizeBesideTheMainEnsemble) {
  Set set = write_set("size", make_hertz2d(), make_linear2d(), make_hertz3d());
  write_system(set.root / "h-big", make_hertz2d());
  Set with = set;
  with.args += " --size-check 2d-hertz=" + shell_quote((set.root / "h-big").string());
  std::string err;
  int code = -1;
  const std::string md = run_report(with, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const auto at = md.find("### System size");
  ASSERT_NE(at, std::string::npos);
  // Two 2d-hertz rows (the main ensemble and the size check), and the paper's rho_J beside them.
  const std::string section = md.substr(at, md.find("## ", at + 4) - at);
  std::size_t rows = 0;
  for (std::size_t p = section.find("| 2d-hertz |"); p != std::string::npos; p = section.find("| 2d-hertz |", p + 1)) ++rows;
  EXPECT_EQ(rows, 2u) << section;
  EXPECT_NE(section.find("| 0.842 |"), std::string::npos) << section;
  // Without the option there is no such section; a malformed one is a one-line error.
  EXPECT_EQ(run_report(set).find("### System size"), std::string::npos);
  Set bad = set;
  bad.args += " --size-check 2d-hertz";
  run_report(bad, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("--size-check 2d-hertz: expected NAME=DIR"), std::string::npos) << err;
}

// A run-rr/stages.csv with the wall columns: 1000 contacts and 100 wall
// contacts at every stage, for the contacts table.
void write_wall_log(const fs::path& run, int stages) {
  fs::create_directories(run);
  CsvTable t({"stage", "rho", "contacts", "wall_contacts"});
  for (int k = 0; k < stages; ++k) t.add_row({std::to_string(k), "0.5", "1000", "100"});
  write_table(run / "stages.csv", t);
}

// The main 2d-hertz at 2000 particles and a size check at 500 whose loops
// below jamming fail F1: the check gets its verdicts beside the main ones, in
// the size section and in F1's own section, and its wall contacts; the data
// table names the builds of the runs.
TEST(ReproReport, SizeCheckVerdictsWallContactsAndBuilds) {
  Synth big = make_hertz2d();
  big.particles = 2000;
  Set set = write_set("size-verdicts", big, make_linear2d(), make_hertz3d());
  Synth small = make_hertz2d();
  small.b1_below = 0.02;
  write_system(set.root / "h-small", small);
  write_wall_log(set.root / "h" / "run-01", big.stages);
  write_wall_log(set.root / "h-small" / "run-01", small.stages);
  std::ofstream(set.root / "h" / "run-01" / "run.txt", std::ios::app)
      << "build = feed123\nresumed_build = beef456 at stage 3\n";
  set.args += " --size-check 2d-hertz=" + shell_quote((set.root / "h-small").string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_EQ(verdict_of(md, "F1"), "holds");
  EXPECT_NE(md.find("| 2d-hertz at 500 particles (4 realizations) | F1: holds → **does not hold** |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("*Measured elsewhere.* With 2d-hertz at 500 particles (4 realizations): **does not hold**.\n"),
            std::string::npos);
  EXPECT_NE(md.find("*Measured elsewhere.* With 2d-hertz at 500 particles (4 realizations): **holds** (as here).\n"),
            std::string::npos);
  // Both sizes in the wall-contacts table: Z_pp = 2 * 1000 / N.
  EXPECT_NE(md.find("| 2d-hertz | 2000 | first jammed | 0.800 | 1 | 1.00 | 1.05 | 0.050 | ≈ 3 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 2d-hertz | 500 | first jammed | 0.800 | 1 | 4.00 | 4.20 | 0.200 | ≈ 3 |"), std::string::npos)
      << md;
  // The builds, and which systems are at the paper's size.
  EXPECT_NE(md.find("| 0.700 – 0.900 | `feed123`, `beef456` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.700 – 0.900 | not recorded (runs made before run.txt named its build) |"), std::string::npos);
  EXPECT_NE(md.find("**Sizes on this page.** `2d-hertz` at the paper's size; `2d-linear` and `3d-hertz` smaller"),
            std::string::npos);
}

// Wall contacts come from the realizations' own stages.csv: two runs of the 3D
// system, 1000 and 1100 particle-particle contacts, 100 and 60 wall contacts,
// 500 particles, give Z_pp = 4.20, (2C + W)/N = 4.36 and W/N = 0.160.
TEST(ReproReport, WallContactsFromTheRealizationsStageLogs) {
  Set set = write_set("walls", make_hertz2d(), make_linear2d(), make_hertz3d());
  EXPECT_EQ(run_report(set).find("### Contacts with the walls"), std::string::npos);  // no stage logs: no section
  const int stages = make_hertz3d().stages;
  for (int r = 0; r < 2; ++r) {
    CsvTable t({"stage", "rho", "contacts", "wall_contacts"});
    for (int k = 0; k < stages; ++k)
      t.add_row({std::to_string(k), "0.5", r == 0 ? "1000" : "1100", r == 0 ? "100" : "60"});
    const fs::path dir = set.root / "d" / (r == 0 ? "run-01" : "run-02");
    fs::create_directories(dir);
    write_table(dir / "stages.csv", t);
  }
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const auto at = md.find("### Contacts with the walls");
  ASSERT_NE(at, std::string::npos);
  const std::string section = md.substr(at, md.find("## ", at + 4) - at);
  EXPECT_NE(section.find("| 3d-hertz | 500 | first jammed | "), std::string::npos) << section;
  EXPECT_NE(section.find(" | 2 | 4.20 | 4.36 | 0.160 | ≈ 6 |"), std::string::npos) << section;
  EXPECT_EQ(section.find("| 2d-hertz |"), std::string::npos) << section;  // no logs for the 2D systems
  // The 3D contact number against the paper's 6: the synthetic Z rises from 1 to 7 across rho_J = 0.55.
  EXPECT_NE(section.find("**⟨k⟩ in 3D** (`3d-hertz`, 500 spheres)"), std::string::npos) << section;
  EXPECT_NE(section.find("it first reaches 6 at ρ = 0.570, 0.020 above our ρ_J."), std::string::npos) << section;
  // A stage log without the wall column is a one-line error naming the file.
  CsvTable bad({"stage", "contacts"});
  bad.add_row({"0", "1"});
  write_table(set.root / "d" / "run-02" / "stages.csv", bad);
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("run-02/stages.csv: no column 'wall_contacts'"), std::string::npos) << err;
}

// The cost section's paragraph on DEM steps and measured CPU ("" when absent).
std::string cost_paragraph(const std::string& md) {
  const auto at = md.find("DEM steps per realization");
  return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
}

// The cost section counts the DEM steps of the stages and of the refinement
// (run-rr/stages.csv, run-rr/refine.csv), estimates the refinement's time at
// the stages' own rate, and gives the workers' CPU from run-rr/cpu.txt.
TEST(ReproReport, CostSectionCountsTheRefinementAndTheWorkersCpu) {
  Set set = write_set("cost", make_hertz2d(), make_linear2d(), make_hertz3d());
  {
    const std::string md = run_report(set);
    EXPECT_EQ(md.find("DEM steps per realization"), std::string::npos);  // no such files: no paragraph
  }
  for (const char* run : {"run-01", "run-02"}) {
    const fs::path dir = set.root / "h" / run;
    fs::create_directories(dir);
    CsvTable st({"stage", "contacts", "wall_contacts", "compression_steps", "relaxation_steps", "wall_seconds"});
    st.add_row({"0", "10", "0", "100000", "900000", "100"});
    st.add_row({"1", "900", "20", "100000", "900000", "100"});
    write_table(dir / "stages.csv", st);
    CsvTable rf({"sub_stage", "compression_steps", "relaxation_steps", "wall_seconds"});
    rf.add_row({"1", "50000", "450000", ""});
    write_table(dir / "refine.csv", rf);
  }
  std::ofstream(set.root / "h" / "run-01" / "cpu.txt") << "# a comment line\n12.5 13.0 stopped\n20.0 21.0 complete\n";
  std::ofstream(set.root / "h" / "run-02" / "cpu.txt") << "30 31 complete\n";
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const std::string para = cost_paragraph(md);
  ASSERT_FALSE(para.empty()) << md;
  EXPECT_NE(para.find("2d-hertz 2.00 M in the stages and 0.50 M in the refinement's sub-stages (20 % of the steps; "
                      "2 of 2 realizations)"),
            std::string::npos)
      << para;
  EXPECT_NE(para.find("the refinement adds about 2d-hertz 50 s per realization"), std::string::npos) << para;
  EXPECT_NE(para.find("Measured CPU of the workers"), std::string::npos) << para;
  EXPECT_NE(para.find("2d-hertz 31 s per realization."), std::string::npos) << para;  // (32.5 + 30) / 2
  EXPECT_EQ(para.find("2d-linear"), std::string::npos) << para;                     // no files of its own
  EXPECT_EQ(para.find("machine.txt"), std::string::npos) << para;                   // no run names its machine
  // Where the runs name their machines (banked by scripts/long-runs.sh), the seconds are said to be theirs.
  std::ofstream(set.root / "h" / "run-01" / "machine.txt") << "cpu = AMD EPYC (family 26, model 2, 2596 MHz)\ncores = 2\n";
  {
    const std::string named = cost_paragraph(run_report(set));
    EXPECT_NE(named.find("They are the seconds of the machines the realizations ran on (run-rr/machine.txt): "
                         "`AMD EPYC (family 26, model 2, 2596 MHz)` (1 realization); 1 others name none."),
              std::string::npos)
        << named;
    std::ofstream(set.root / "h" / "run-02" / "machine.txt") << "cpu = Intel Xeon\n";
    const std::string two = cost_paragraph(run_report(set));
    EXPECT_NE(two.find("(1 realization), `Intel Xeon` (1 realization); a second on one is not a second on another."),
              std::string::npos)
        << two;
  }
  // A realization with a worker killed before it was measured ("- WALL
  // unmeasured", compress-demo's next command) is left out of the mean, and said to be.
  std::ofstream(set.root / "h" / "run-02" / "cpu.txt") << "- 40.0 unmeasured\n30 31 complete\n";
  {
    const std::string part = cost_paragraph(run_report(set));
    EXPECT_NE(part.find("2d-hertz 32 s per realization (1 of 2 realizations; 1 left out, each with a worker process "
                        "killed before it was measured)."),
              std::string::npos)
        << part;  // run-01's 32.5 s alone
  }
  // A CPU record that is not a number is a one-line error naming the file and line.
  std::ofstream(set.root / "h" / "run-02" / "cpu.txt") << "30 31 complete\nlots 1 complete\n";
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("run-02/cpu.txt:2: not a CPU time in seconds"), std::string::npos) << err;
}

namespace {
void write_refined(const fs::path& dir, const std::string& preset, int particles, const std::vector<double>& rho_j,
                   double lo, double hi, bool steps_jam);
}  // namespace

// A realization without run-rr/cpu.txt (a compress-demo older than it) gets
// its CPU from the ensemble's cost.csv where the sampler saw it whole
// (apps/bench/realization_cost.sh, cpu_source "sampled"); with every system
// at the paper's size and window, the full run's cost is that CPU times 20.
TEST(ReproReport, CostSectionTakesSampledCpuFromCostCsv) {
  Synth h = make_hertz2d(), l = make_linear2d(), d = make_hertz3d();
  h.particles = l.particles = 2000;
  d.particles = 4000;
  Set set = write_set("sampled", h, l, d);
  for (const char* sys : {"h", "l", "d"}) {
    {  // the paper's relaxation window, as the paper-size presets have it
      const fs::path run_txt = set.root / sys / "run-01" / "run.txt";
      std::string text = read_text(run_txt);
      const auto w = text.find("relax_window = 20000");
      ASSERT_NE(w, std::string::npos);
      text.replace(w, std::string("relax_window = 20000").size(), "relax_window = 150000");
      std::ofstream(run_txt) << text;
    }
    for (const char* run : {"run-01", "run-02", "run-03"}) {
      const fs::path dir = set.root / sys / run;
      fs::create_directories(dir);
      CsvTable st({"stage", "contacts", "wall_contacts", "compression_steps", "relaxation_steps", "wall_seconds"});
      st.add_row({"0", "10", "0", "100000", "900000", "1000"});
      write_table(dir / "stages.csv", st);
    }
  }
  // 2d-hertz: run-01 recorded (60 s), run-02 sampled (90 s), run-03 unknown.
  std::ofstream(set.root / "h" / "run-01" / "cpu.txt") << "# header\n60 61 complete\n";
  const std::string header =
      "realization,stage_compression_steps,stage_relaxation_steps,stage_windows,refine_steps,refine_windows,processes,"
      "cpu_seconds,cpu_source\n";
  std::ofstream(set.root / "h" / "cost.csv") << header << "1,100000,900000,6,0,0,1,61,cpu.txt\n"
                                             << "2,100000,900000,6,0,0,1,90,sampled\n3,100000,900000,6,0,0,2,,\n";
  // 2d-linear and 3d-hertz: every realization sampled, 120 s and 600 s each.
  for (const auto& [sys, cpu] : {std::pair{"l", "120"}, std::pair{"d", "600"}}) {
    std::ofstream out(set.root / sys / "cost.csv");
    out << header;
    for (int r = 1; r <= 3; ++r) out << r << ",100000,900000,6,0,0,1," << cpu << ",sampled\n";
  }
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const std::string para = cost_paragraph(md);
  ASSERT_FALSE(para.empty()) << md;
  EXPECT_NE(para.find("the `sampled` cpu_seconds of the ensemble's cost.csv"), std::string::npos) << para;
  // (60 + 90) / 2 = 75 s over two of three realizations, one of them sampled.
  EXPECT_NE(para.find("2d-hertz 75 s per realization (2 of 3 realizations, 1 sampled), 2d-linear 2.0 min per "
                      "realization (sampled), 3d-hertz 10.0 min per realization (sampled)."),
            std::string::npos)
      << para;
  // Every system at the paper's size and window: the DEM section says so.
  EXPECT_NE(md.find("- **Relaxation windows.** The paper relaxes in windows of 1.5 × 10^5 steps (*paper*); so do ours "
                    "(below)."),
            std::string::npos);
  EXPECT_NE(md.find("- **3D jamming.** At the paper's size (4000 spheres) ours jam at ρ_J = 0.550 against the paper's "
                    "0.57 (*paper*) (\"Contacts with the walls\" gives the share of particles at a wall)."),
            std::string::npos);
  // 20 x (75 s + 120 s + 600 s) = 4.42 h of CPU, 2.21 h of wall time on two cores.
  EXPECT_NE(md.find("**Its cost**, from ours: the workers' measured CPU per realization above, times 20 realizations, "
                    "gives **4.4 h** of CPU time for the three systems, about 2.2 h of wall time"),
            std::string::npos)
      << md.substr(md.find("## Realizations, cost"));
  EXPECT_NE(md.find("**What these times are of.** They are the cost of our runs, not a measurement of the command "
                    "above: ours go on past the paper's largest ρ (`2d-linear` to 0.900), where that command stops at "
                    "the paper's.\n"),
            std::string::npos)
      << md.substr(md.find("## Realizations, cost"));
  {
    // A refinement set with runs of its own (the same seeds again, for a
    // system whose runs the DEM stopped before their refinement): its measured
    // CPU is named and added to its system's.
    const fs::path dir = set.root / "refined-l";
    write_refined(dir, "2d-linear", 2000, {0.785, 0.79}, 0.78, 0.80, true);
    for (const char* run : {"run-01", "run-02"}) {
      fs::create_directories(dir / run);
      CsvTable st({"stage", "contacts", "wall_contacts", "compression_steps", "relaxation_steps", "wall_seconds"});
      st.add_row({"0", "10", "0", "100000", "900000", "1000"});
      write_table(dir / run / "stages.csv", st);
    }
    std::ofstream(dir / "cost.csv") << header << "1,100000,900000,6,0,0,1,30,sampled\n2,100000,900000,6,0,0,1,30,sampled\n";
    Set with = set;
    with.args += " --refined 2d-linear=" + shell_quote(dir.string());
    const std::string md2 = run_report(with, &err, &code);
    ASSERT_EQ(code, 0) << err;
    EXPECT_NE(md2.find("its workers' measured CPU: `2d-linear`'s (" + dir.generic_string() +
                       ", 2 realizations) 30 s per realization (sampled). The cost below adds it to that system's, per "
                       "realization."),
              std::string::npos)
        << md2.substr(md2.find("## Realizations, cost"));
    // 20 x (75 s + (120 s + 30 s) + 600 s) = 4.58 h of CPU, 2.29 h of wall time on two cores.
    EXPECT_NE(md2.find("gives **4.6 h** of CPU time for the three systems, about 2.3 h of wall time"), std::string::npos)
        << md2.substr(md2.find("## Realizations, cost"));
    EXPECT_EQ(md.find("The refinement set of a system"), std::string::npos);  // without the set
  }
  // A cost.csv without its columns, or with a bad value, is a one-line error naming it.
  std::ofstream(set.root / "d" / "cost.csv") << "realization,cpu_seconds\n1,5\n";
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("cost.csv"), std::string::npos) << err;
  EXPECT_NE(err.find("cpu_source"), std::string::npos) << err;
  std::ofstream(set.root / "d" / "cost.csv") << header << "0,1,1,1,0,0,1,5,sampled\n";
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("d/cost.csv: row 1: realization must be a whole number from 1"), std::string::npos) << err;
}

// The DEM section says whether every stage relaxed before the window cap
// (run-rr/stages.csv `relaxed`), and names the systems with stages that did not.
TEST(ReproReport, StagesThatDidNotRelaxAreNamed) {
  Set set = write_set("unrelaxed", make_hertz2d(), make_linear2d(), make_hertz3d());
  for (const char* sys : {"h", "l"}) {
    fs::create_directories(set.root / sys / "run-01");
    CsvTable st({"stage", "contacts", "wall_contacts", "relaxed"});
    st.add_row({"0", "10", "0", "1"});
    st.add_row({"1", "900", "20", std::string(sys) == "h" ? "0" : "1"});
    write_table(set.root / sys / "run-01" / "stages.csv", st);
  }
  std::string err;
  int code = -1;
  std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("**Stages that ended at the cap of 40 windows without relaxing** (run-rr/stages.csv `relaxed` = 0; "
                    "their packings were still moving when measured): 2d-hertz 1 of 2."),
            std::string::npos)
      << md;
  CsvTable ok({"stage", "contacts", "wall_contacts", "relaxed"});
  ok.add_row({"0", "10", "0", "1"});
  write_table(set.root / "h" / "run-01" / "stages.csv", ok);
  md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("Every stage of every realization met the relaxation criterion before the cap of 40 windows "
                    "(run-rr/stages.csv `relaxed`, 3 stages of 2 systems)."),
            std::string::npos)
      << md;
}

// A realization the DEM stopped part-way (compress-demo --keep-stopped:
// tables/stopped.csv) is named in the DEM section with where it stopped, and
// the section says its completed stages are the tables'; a bad row is refused
// with the file's name.
TEST(ReproReport, RealizationsTheDemStoppedAreNamed) {
  Set set = write_set("stopped", make_hertz2d(), make_linear2d(), make_hertz3d());
  CsvTable t({"realization", "seed", "stages", "rho", "stopped_stage", "stopped_target_rho", "cause"});
  t.add_row({"2", "2", "21", "0.92000003", "21", "0.940000", "overload"});
  write_table(set.root / "l" / "tables" / "stopped.csv", t);
  fs::create_directories(set.root / "l" / "run-02");
  std::ofstream(set.root / "l" / "run-02" / "progress.txt")
      << "# compress-demo progress\nstate = failed: stage 21 (rho -> 0.940000): a contact was squeezed to 0.25\n";
  std::string err;
  int code = -1;
  std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("- **Realizations the DEM stopped.** `2d-linear` at "), std::string::npos) << md;
  EXPECT_NE(md.find(" particles, 1 of "), std::string::npos) << md;
  EXPECT_NE(md.find("(realization 2 (seed 2) after stage 20 at ρ = 0.920, in the stage to ρ = 0.940: an overload at "
                    "rest). The tables hold the stages each completed (`compress-demo --keep-stopped`"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("An overload is a contact squeezed past the overlap limit"), std::string::npos) << md;
  // Realizations that stopped alike are one entry, in the order they first appear.
  t.add_row({"3", "13", "20", "0.90000004", "20", "0.920000", "overload"});
  t.add_row({"4", "14", "21", "0.92000003", "21", "0.940000", "overload"});
  t.add_row({"1", "11", "20", "0.90000004", "20", "0.920000", "blow-up"});
  write_table(set.root / "l" / "tables" / "stopped.csv", t);
  md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find(" particles, 4 of 4 ("), std::string::npos) << md;
  EXPECT_NE(md.find("; the DEM stopped 4 of 4 realizations of `2d-linear` part-way (above), so their times lack the "
                    "stages after the stop and the refinement of ρ_J.\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("(realizations 2, 4 (seeds 2, 14) after stage 20 at ρ = 0.920, in the stage to ρ = 0.940: an "
                    "overload at rest; realization 3 (seed 13) after stage 19 at ρ = 0.900, in the stage to ρ = "
                    "0.920: an overload at rest; realization 1 (seed 11) after stage 19 at ρ = 0.900, in the stage "
                    "to ρ = 0.920: an unstable step)"),
            std::string::npos)
      << md;
  fs::remove(set.root / "l" / "tables" / "stopped.csv");
  md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_EQ(md.find("Realizations the DEM stopped"), std::string::npos) << md;
  std::ofstream(set.root / "l" / "tables" / "stopped.csv")
      << "realization,seed,stages,rho,stopped_stage,stopped_target_rho,cause\n2,2,,0.92,21,0.94,overload\n";
  md = run_report(set, &err, &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(err.find("stopped.csv"), std::string::npos) << err;
  // A realization the ensemble does not have (it has 4).
  std::ofstream(set.root / "l" / "tables" / "stopped.csv")
      << "realization,seed,stages,rho,stopped_stage,stopped_target_rho,cause\n2,2,21,0.92,21,0.94,overload\n"
         "5,5,21,0.92,21,0.94,overload\n";
  md = run_report(set, &err, &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(err.find("stopped.csv: line 3: realization 5 is not one of the ensemble's 4"), std::string::npos) << err;
}

// The analysing binary of each system's tables (tables/analysis.txt `build`),
// where recorded, is named under the data table; without it, nothing is said.
TEST(ReproReport, AnalysisBuildIsNamedWhereRecorded) {
  Set set = write_set("analysis-build", make_hertz2d(), make_linear2d(), make_hertz3d());
  std::string err;
  int code = -1;
  std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_EQ(md.find("by the analysis of compress-demo"), std::string::npos) << md;
  std::ofstream(set.root / "d" / "tables" / "analysis.txt") << "# the analysis options\nbuild = 0123abcd4567\n";
  md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("The tables were computed from those runs by the analysis of compress-demo (tables/analysis.txt "
                    "`build`; it reads the runs and changes none): `3d-hertz` `0123abcd4567`."),
            std::string::npos)
      << md;
}

// The findings are one table: fifteen rules F1 .. F15 in order, each with its
// texts and both functions; with no system at all every one is unmeasurable.
TEST(ReproReport, FindingsAreOneTableOfRules) {
  namespace fr = forcenet::report;
  const auto rules = fr::finding_rules();
  ASSERT_EQ(rules.size(), 15u);
  const fr::Criteria c;
  for (std::size_t k = 0; k < rules.size(); ++k) {
    EXPECT_EQ(std::string(rules[k].id), "F" + std::to_string(k + 1));
    EXPECT_FALSE(std::string(rules[k].title).empty());
    EXPECT_NE(std::string(rules[k].paper).find("Sec. "), std::string::npos) << rules[k].id;
    EXPECT_FALSE(rules[k].criterion(c).empty()) << rules[k].id;
    EXPECT_EQ(rules[k].judge({}, c).verdict, fr::Verdict::unmeasurable) << rules[k].id;
  }
  const auto findings = fr::evaluate_findings({}, c);
  ASSERT_EQ(findings.size(), rules.size());
  EXPECT_EQ(findings[0].criterion, rules[0].criterion(c));
}

// Evidence renders as a markdown table, an empty cell as "| |", and a note after a blank line.
TEST(ReproReport, EvidenceRendersAsMarkdown) {
  forcenet::report::Evidence e;
  EXPECT_EQ(e.markdown(), "");
  e.note = "only a note.\n";
  EXPECT_EQ(e.markdown(), "only a note.\n");
  e.columns = {"system", "x", "y"};
  e.rows = {{"2d-hertz", "1", ""}, {"3d-hertz", "—", "2"}};
  EXPECT_EQ(e.markdown(), "| system | x | y |\n|---|---|---|\n| 2d-hertz | 1 | |\n| 3d-hertz | — | 2 |\n\nonly a note.\n");
  e.note.clear();
  EXPECT_EQ(e.markdown(), "| system | x | y |\n|---|---|---|\n| 2d-hertz | 1 | |\n| 3d-hertz | — | 2 |\n");
}

namespace {

// One realization's stage log for the sensitivity study: 11 stages from
// rho = 0.70 in steps of 0.02 (the last at `rho_max` when complete, fewer
// otherwise); Z = 2C/N jumps from 1 to 4 between `jump` and jump + 0.02, so its
// steepest rise is at jump + 0.01; 50 wall contacts at every stage.
// With unrelaxed_from >= 0 it has a `relaxed` column, 0 from that stage on.
void write_stage_log(const fs::path& dir, double jump, int stages = 11, const std::string& build = "",
                     int unrelaxed_from = -1) {
  fs::create_directories(dir);
  std::vector<std::string> columns{"stage", "target_rho", "rho", "Z", "contacts", "wall_contacts"};
  if (unrelaxed_from >= 0) columns.push_back("relaxed");
  CsvTable t(columns);
  for (int k = 0; k < stages; ++k) {
    const double rho = 0.70 + 0.02 * k;
    const double z = rho > jump + 0.01 ? 4.0 : 1.0;
    std::vector<std::string> row{std::to_string(k), num(rho), num(rho), num(z), num(z * 500 / 2), "50"};
    if (unrelaxed_from >= 0) row.push_back(k >= unrelaxed_from ? "0" : "1");
    t.add_row(row);
  }
  write_table(dir / "stages.csv", t);
  std::ofstream(dir / "run.txt") << "preset = 2d-hertz\nseed = 1\n" << (build.empty() ? "" : "build = " + build + "\n");
}

void write_setting(const fs::path& dir, const std::string& mu, int planned, int count = 500) {
  fs::create_directories(dir);
  std::ofstream(dir / "ensemble.txt") << "realizations = " << planned << "\nbase_seed = 1\npreset = 2d-hertz\nmu = " << mu
                                      << "\ncount = " << count << "\nrho_max = 0.9\n";
}

}  // namespace

TEST(ReproReport, SensitivityStudyTableFromTheSettingsRuns) {
  Set set = write_set("sensitivity", make_hertz2d(), make_linear2d(), make_hertz3d());
  const fs::path study = set.root / "sensitivity";
  write_setting(study / "preset", "0.5", 3);
  for (int r = 1; r <= 3; ++r) write_stage_log(study / "preset" / ("run-0" + std::to_string(r)), 0.80, 11, r == 1 ? "abc123" : "");
  write_setting(study / "mu-0", "0", 4);
  for (int r = 1; r <= 3; ++r) write_stage_log(study / "mu-0" / ("run-0" + std::to_string(r)), 0.84);
  write_stage_log(study / "mu-0" / "run-04", 0.84, 6);  // under way: not counted
  // A complete setting with its tables: loops below jamming in 2d-hertz, which fails F1.
  Synth loops = make_hertz2d();
  loops.b1_below = 0.02;
  write_system(study / "gamma-t-0", loops);
  write_setting(study / "gamma-t-0", "0.5", 4);
  for (int r = 1; r <= 4; ++r) write_stage_log(study / "gamma-t-0" / ("run-0" + std::to_string(r)), 0.80);
  set.args += " --sensitivity " + shell_quote(study.string());

  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const auto at = md.find("## What moves ρ_J");
  ASSERT_NE(at, std::string::npos);
  const std::string section = md.substr(at, md.find("\n## ", at) - at);
  EXPECT_NE(section.find("| preset | (the preset) | 3 of 3 | 0.8100 ± 0.0000 | — | -0.0320 | 4.00 | 4.10 | — | — |"),
            std::string::npos)
      << section;
  EXPECT_NE(section.find("| mu-0 | mu = 0 | 3 of 4 (1 under way) | 0.8500 ± 0.0000 | +0.0400 | +0.0080 | 4.00 | 4.10 "
                         "| — | — |"),
            std::string::npos)
      << section;
  // The preset comes first; the complete setting shows its tables' columns and its changed verdict.
  EXPECT_LT(section.find("| preset |"), section.find("| gamma-t-0 |"));
  EXPECT_NE(section.find("| gamma-t-0 | — | 4 of 4 | 0.8100 ± 0.0000 | +0.0000 | -0.0320 | 4.00 | 4.10 | 0.8000 | — |"),
            std::string::npos)
      << section;
  EXPECT_NE(section.find("| gamma-t-0 | F1: holds → **does not hold**"), std::string::npos) << section;
  EXPECT_NE(section.find("2 of the 3 settings begun have all their realizations"), std::string::npos) << section;
  EXPECT_NE(section.find("within ±0.015 of the paper's ρ_J: mu-0"), std::string::npos) << section;
  EXPECT_NE(section.find("by more than twice the standard error of the difference (refined ρ_J where both have it): mu-0 (+0.040)"), std::string::npos)
      << section;
  EXPECT_NE(section.find("`abc123`; not recorded for runs made before"), std::string::npos) << section;
  EXPECT_EQ(section.find("nan"), std::string::npos) << section;
  // The regenerate command repeats the option.
  EXPECT_NE(md.find(" --sensitivity " + study.generic_string() + " "), std::string::npos);

  // A stage log without a needed column is a one-line error naming the file.
  CsvTable bad({"stage", "rho"});
  bad.add_row({"0", "0.5"});
  write_table(study / "mu-0" / "run-02" / "stages.csv", bad);
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("mu-0/run-02/stages.csv: no column 'target_rho'"), std::string::npos) << err;
  // So is a directory that does not exist.
  set.args += " --sensitivity " + shell_quote((set.root / "nowhere").string());
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
}

// The main 2d-hertz at another size than the study's settings: the settings'
// verdicts are compared with the preset's setting, and the preset's row shows
// what the size changes.
TEST(ReproReport, SensitivityVerdictsAgainstThePresetOfTheSameSize) {
  Synth big = make_hertz2d();
  big.particles = 2000;
  Set set = write_set("sensitivity-size", big, make_linear2d(), make_hertz3d());
  const fs::path study = set.root / "sensitivity";
  Synth loops = make_hertz2d();
  loops.b1_below = 0.02;  // fails F1, in the preset's setting and in gamma-t-0 alike
  for (const char* name : {"preset", "gamma-t-0"}) {
    write_system(study / name, loops);
    write_setting(study / name, "0.5", 4);
    for (int r = 1; r <= 4; ++r) write_stage_log(study / name / ("run-0" + std::to_string(r)), 0.80);
  }
  std::ofstream(set.root / "h" / "ensemble.txt", std::ios::app) << "count = 2000\nmu = 0.5\n";
  set.args += " --sensitivity " + shell_quote(study.string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("against the preset's setting (500 particles, as every setting)"), std::string::npos) << md;
  // What the preset's setting sets otherwise than the main ensemble (mu is the same, so not named).
  EXPECT_NE(md.find("which differs from it in count = 500 (not 2000) (ensemble.txt)"), std::string::npos) << md;
  EXPECT_NE(md.find("| preset | F1: holds → **does not hold** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gamma-t-0 | none (every verdict as with the preset) |"), std::string::npos) << md;
  EXPECT_NE(md.find("*Measured elsewhere.* Sensitivity settings (against the preset's setting, **does not hold**): "
                    "none changes the verdict."),
            std::string::npos)
      << md;
}

// A setting at the main ensemble's size (NAME-paper) is compared with the main
// 2d-hertz ensemble, not with the small preset: its Δρ_J, its "differs from"
// cell and the "moves ρ_J" line are against the main realizations.
TEST(ReproReport, SensitivitySettingAtTheMainSizeAgainstTheMainEnsemble) {
  Synth big = make_hertz2d();
  big.particles = 2000;
  Set set = write_set("sensitivity-main-size", big, make_linear2d(), make_hertz3d());
  std::ofstream(set.root / "h" / "ensemble.txt", std::ios::app) << "count = 2000\nmu = 0.5\nrho_max = 0.9\n";
  for (int r = 1; r <= 4; ++r) write_stage_log(set.root / "h" / ("run-0" + std::to_string(r)), 0.80);  // rho_J 0.81
  const fs::path study = set.root / "sensitivity";
  write_setting(study / "preset", "0.5", 3);
  for (int r = 1; r <= 3; ++r) write_stage_log(study / "preset" / ("run-0" + std::to_string(r)), 0.78);  // 0.79
  write_setting(study / "mu-0-paper", "0", 2, 2000);
  for (int r = 1; r <= 2; ++r) write_stage_log(study / "mu-0-paper" / ("run-0" + std::to_string(r)), 0.84);  // 0.85
  set.args += " --sensitivity " + shell_quote(study.string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("| mu-0-paper | mu = 0 (at 2000 particles, against the main ensemble) | 2 of 2 | 0.8500 ± 0.0000 | "
                    "+0.0400 | +0.0080 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| preset | (the preset) | 3 of 3 | 0.7900 ± 0.0000 | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("by more than twice the standard error of the difference (refined ρ_J where both have it): mu-0-paper (+0.040)"), std::string::npos)
      << md;
  // Near the paper's rho_J, but without its tables there is no Z to judge: not an explanation.
  EXPECT_NE(md.find("at the first jammed stage): mu-0-paper ρ_J 0.8500, Z — (tables not yet made). None does, so none "
                    "of them explains the gap."),
            std::string::npos)
      << md;
  // With its tables (every realization in) and Z = 3.1 at the first jammed stage it would be one, pending 3D.
  write_system(study / "mu-0-paper", make_hertz2d());
  write_setting(study / "mu-0-paper", "0", 2, 2000);
  {
    const fs::path file = study / "mu-0-paper" / "tables" / "transitions.csv";
    const CsvTable t = forcenet::io::read_csv_table(file);
    std::vector<std::string> columns = t.columns(), row;
    columns.push_back("Z_jammed");
    CsvTable with(columns);
    for (std::size_t k = 0; k < t.columns().size(); ++k) row.push_back(t.columns()[k] == "realizations" ? "2" : t.text(0, k));
    row.push_back("3.1");
    with.add_row(row);
    write_table(file, with);
  }
  const std::string md2 = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md2.find("at the first jammed stage): mu-0-paper ρ_J 0.8500, Z 3.10. mu-0-paper does; an explanation must "
                     "also leave 3D at ≈ 0.57"),
            std::string::npos)
      << md2;
}

// A realization's run-rr/refine.csv with two probes of the stage bracket
// [0.80, 0.82] (stages 5 and 6 of write_stage_log): sub-stage j unjammed, j + 1
// jammed, so its refined rho_J is 0.80 + 0.0025 (j + 1/2).
void write_refine(const fs::path& dir, int j) {
  std::string text =
      "sub_stage,kind,target_rho,rho,Z,jammed,compression_steps,relaxation_steps,relax_windows,refine_step,lo_stage,"
      "hi_stage,lo_rho,hi_rho,lo_Z,hi_Z,Z_half,refined_lo,refined_hi,rho_J,fine_jammed,fine_lo,fine_hi,fine_rho_J\n";
  const double lo = 0.80 + 0.0025 * j, hi = lo + 0.0025;
  for (int k : {j, j + 1}) {
    char row[400];
    std::snprintf(row, sizeof row, "%d,probe,%.6f,%.6f,%.1f,%d,1000,300000,2,0.0025,5,6,0.8,0.82,1,4,2.5,%.6f,%.6f,%.6f,0,0.8,,\n",
                  k, 0.80 + 0.0025 * k, 0.80 + 0.0025 * k, k == j ? 1.0 : 3.5, k == j ? 0 : 1, lo, hi, 0.5 * (lo + hi));
    text += row;
  }
  std::ofstream(dir / "refine.csv") << text;
}

// Where the settings' realizations refined rho_J (run-rr/refine.csv), a second
// table gives it at the sub-stage step, against the preset's or, for a setting
// at the main size, the main ensemble's refined rho_J.
TEST(ReproReport, SensitivityRefinedRhoJAtTheSubStageStep) {
  Synth big = make_hertz2d();
  big.particles = 2000;
  Set set = write_set("sensitivity-refined", big, make_linear2d(), make_hertz3d());
  std::ofstream(set.root / "h" / "ensemble.txt", std::ios::app) << "count = 2000\nmu = 0.5\nrho_max = 0.9\n";
  for (int r = 1; r <= 2; ++r) {
    write_stage_log(set.root / "h" / ("run-0" + std::to_string(r)), 0.80);
    write_refine(set.root / "h" / ("run-0" + std::to_string(r)), 4);  // 0.81125
  }
  const fs::path study = set.root / "sensitivity";
  write_setting(study / "preset", "0.5", 2);
  write_setting(study / "spring-none-paper", "0.5", 2, 2000);
  for (int r = 1; r <= 2; ++r) {
    write_stage_log(study / "preset" / ("run-0" + std::to_string(r)), 0.80);
    write_refine(study / "preset" / ("run-0" + std::to_string(r)), r);  // 0.80375, 0.80625
    // Its stages from 0.82 on (the sixth) never relax, in run-01.
    write_stage_log(study / "spring-none-paper" / ("run-0" + std::to_string(r)), 0.80, 11, "", r == 1 ? 6 : 99);
    write_refine(study / "spring-none-paper" / ("run-0" + std::to_string(r)), 2 + 2 * r);  // 0.81125, 0.81625
  }
  set.args += " --sensitivity " + shell_quote(study.string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  const auto at = md.find("ρ_J at the sub-stage resolution (run-rr/refine.csv");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string part = md.substr(at, md.find("\n\n", md.find("| setting |", at)) - at);
  EXPECT_NE(part.find("| preset | 2 of 2 | [0.800, 0.820] | 0.0025 | 0.8050 ± 0.0013 | 0.0018 | — |"),
            std::string::npos)
      << part;
  // (0.81125 + 0.81625) / 2 - 0.81125 = +0.0025; its se 0.0025 (sd 0.0035 over two), the main one 0.
  EXPECT_NE(part.find("| spring-none-paper | 2 of 2 | [0.800, 0.820] | 0.0025 | 0.8137 ± 0.0025 | 0.0035 | "
                      "+0.0025 ± 0.0025 (vs main: 0.8113) |"),
            std::string::npos)
      << part;
  // "Where it stands" judges the move on the refined values where both have
  // them: +0.0025 against twice 0.0025 is no move.
  {
    const auto w = md.find("**Where it stands.**");
    ASSERT_NE(w, std::string::npos) << md;
    const std::string stands = md.substr(w, md.find('\n', w) - w);
    EXPECT_NE(stands.find("none moves ρ_J from the preset's by more than twice the standard error of the difference"),
              std::string::npos)
        << stands;
  }
  // Both at 0.81625: +0.0050 on the refined values, a move the stage estimator (the same stages) cannot see.
  {
    for (int r = 1; r <= 2; ++r) write_refine(study / "spring-none-paper" / ("run-0" + std::to_string(r)), 6);
    const std::string again = run_report(set, &err, &code);
    ASSERT_EQ(code, 0) << err;
    EXPECT_NE(again.find("(refined ρ_J where both have it): spring-none-paper (+0.0050, refined)."), std::string::npos)
        << again.substr(again.find("**Where it stands.**"), 1200);
    for (int r = 1; r <= 2; ++r) write_refine(study / "spring-none-paper" / ("run-0" + std::to_string(r)), 2 + 2 * r);
  }
  EXPECT_NE(md.find("**Stages that did not relax.** These stages ended at the cap of 40 relaxation windows"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("still moving when measured: spring-none-paper 5 of its 22 stages (target ρ 0.820–0.900). Every "
                    "other stage of the study relaxed."),
            std::string::npos)
      << md;
  // A refine.csv that contradicts itself is a one-line error naming it.
  std::ofstream(study / "preset" / "run-02" / "refine.csv", std::ios::app) << "9,jump,0.9,0.9,1,0,1,1,1,0.0025,5,6,0.8,0.82,1,4,2.5,0.8025,0.805,0.80375,0,0.8,,\n";
  run_report(set, &err, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("preset/run-02/refine.csv"), std::string::npos) << err;
}

// With the 3D system at two sizes, a line sets their contact numbers at the
// first jammed stage side by side (synthetic Z at rho_J: (z_low + z_high) / 2).
TEST(ReproReport, ContactNumberIn3DAgainstTheSize) {
  Set set = write_set("k3d-sizes", make_hertz2d(), make_linear2d(), make_hertz3d());
  Synth big = make_hertz3d();
  big.particles = 4000;
  big.z_high = 9;
  write_system(set.root / "d4000", big);
  for (const char* sys : {"d", "d4000"}) {
    CsvTable t({"stage", "rho", "contacts", "wall_contacts"});
    for (int k = 0; k < big.stages; ++k) t.add_row({std::to_string(k), "0.5", "1000", "100"});
    fs::create_directories(set.root / sys / "run-01");
    write_table(set.root / sys / "run-01" / "stages.csv", t);
  }
  set.args += " --size-check 3d-hertz=" + shell_quote((set.root / "d4000").string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("**⟨k⟩ in 3D** (`3d-hertz`, 4000 spheres)"), std::string::npos) << md;
  EXPECT_NE(md.find("**⟨k⟩ in 3D against the size.** Z (rattlers removed) at the first jammed stage: 4.00 with 500 "
                    "spheres (ρ = 0.550, ρ_J = 0.550); 5.00 with 4000 spheres (ρ = 0.550, ρ_J = 0.550). The paper's ≈ 6 "
                    "is for ≈ 4000 spheres (*paper*)."),
            std::string::npos)
      << md;
}

// A realization the DEM stopped (progress.txt `state = failed: ...`) is counted
// as stopped, not as under way, and the section names where and why.
TEST(ReproReport, SensitivityRealizationsStoppedByTheDem) {
  Set set = write_set("sensitivity-stopped", make_hertz2d(), make_linear2d(), make_hertz3d());
  const fs::path study = set.root / "sensitivity";
  write_setting(study / "preset", "0.5", 2);
  for (int r = 1; r <= 2; ++r) write_stage_log(study / "preset" / ("run-0" + std::to_string(r)), 0.80);
  write_setting(study / "mu-1", "1", 4);
  for (int r = 1; r <= 2; ++r) write_stage_log(study / "mu-1" / ("run-0" + std::to_string(r)), 0.78);
  write_stage_log(study / "mu-1" / "run-03", 0.78, 8);  // stopped by the DEM
  std::ofstream(study / "mu-1" / "run-03" / "progress.txt")
      << "# compress-demo progress\nstate = failed: stage 7 (rho -> 0.84): a contact was squeezed to 0.25\npid = 1\n";
  write_stage_log(study / "mu-1" / "run-04", 0.78, 5);  // under way
  std::ofstream(study / "mu-1" / "run-04" / "progress.txt") << "state = running\n";
  set.args += " --sensitivity " + shell_quote(study.string());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("| mu-1 | mu = 1 | 2 of 4 (1 under way) (1 stopped by the DEM) | 0.7900 ± 0.0000 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("**mu-1**: 1 of 4 realizations stopped by the DEM (their progress.txt `state`): run-03 at ρ → 0.840. "
                    "The first says: \"run-03: failed: stage 7 (rho -> 0.84): a contact was squeezed to 0.25\""),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("1 of the 2 settings begun have all their realizations; the study continues"), std::string::npos)
      << md;
  // Once the last one is stopped too, the setting has ended: nothing to continue.
  std::ofstream(study / "mu-1" / "run-04" / "progress.txt") << "state = failed: stage 4 (rho -> 0.78): blew up\n";
  const std::string ended = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(ended.find("| mu-1 | mu = 1 | 2 of 4 (2 stopped by the DEM) |"), std::string::npos) << ended;
  EXPECT_NE(ended.find("1 of the 2 settings begun have all their realizations; 1 has the rest of its realizations "
                       "stopped by the DEM (above). Of the settings"),
            std::string::npos)
      << ended;
}

TEST(ReproReport, PhiCPooledOverRealizationsBesideThePerRealizationMean) {
  // The per-realization mean of phi_c (stages.csv phi_c) set 0.3 above the
  // ratio of the stage-mean moments Z / (k2 - Z): the page gives both, and the
  // pooled one comes from Z and k2 alone. At rho_J = 0.80: Z = 2.5, k2 = 6.75.
  Synth h = make_hertz2d();
  h.phi_c_offset = 0.3;
  const Set set = write_set("phi-pooled", h, make_linear2d(), make_hertz3d());
  std::string err;
  int code = -1;
  const std::string md = run_report(set, &err, &code);
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(md.find("| 2d-hertz | φ_c at ρ_J | pooled 0.588; per-realization mean 0.888 ± 0.010; 1/(⟨k⟩ − 1) = 0.667 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("### φ_c at each stage"), std::string::npos);
  EXPECT_NE(md.find("| 2d-hertz | 0.800 | 2.500 | 6.750 | 0.588 | 0.888 ± 0.010 | 0.667 |"), std::string::npos);
  // The other systems' two values agree (offset 0).
  EXPECT_NE(md.find("| 2d-linear | φ_c at ρ_J | pooled 0.588; per-realization mean 0.588 ± 0.010;"), std::string::npos);
  // Far below jamming (Z = 1, k2 = 1.5): pooled 2, mean 2.3.
  EXPECT_NE(md.find("| 2d-hertz | 0.700 | 1.000 | 1.500 | 2.000 | 2.300 ± 0.010 |"), std::string::npos);
  EXPECT_EQ(md.find("nan"), std::string::npos);
}

// --refined: rho_J at the sub-stage resolution (compress-demo --refine-step).
namespace {

void write_refined(const fs::path& dir, const std::string& preset, int particles, const std::vector<double>& rho_j,
                   double lo = 0.78, double hi = 0.80, bool steps_jam = true) {
  CsvTable tr({"preset", "dim", "law", "particles", "realizations"});
  tr.add_row({preset, "2", "linear", std::to_string(particles), std::to_string(rho_j.size())});
  CsvTable t({"realization", "refined", "refine_step", "lo_stage", "hi_stage", "lo_rho", "hi_rho", "lo_Z", "hi_Z",
              "Z_half", "probes", "steps", "refined_lo", "refined_hi", "resolved", "rho_J", "fine_jammed", "fine_lo",
              "fine_hi", "fine_rho_J"});
  // The steps: the first realization never jams up to 0.82, the others a step above the probes' bracket.
  for (std::size_t r = 0; r < rho_j.size(); ++r) {
    const bool unjammed = r == 0 || !steps_jam;
    t.add_row({std::to_string(r + 1), "1", "0.0025", "4", "5", num(lo), num(hi), "0.5", "3.1", "1.8", "3",
               unjammed ? "16" : "6", num(rho_j[r] - 0.00125), num(rho_j[r] + 0.00125), "1", num(rho_j[r]),
               unjammed ? "0" : "1", unjammed ? "0.82" : num(rho_j[r] + 0.00125), unjammed ? "" : num(rho_j[r] + 0.00375),
               unjammed ? "" : num(rho_j[r] + 0.0025)});
  }
  fs::create_directories(dir / "tables");
  write_table(dir / "tables" / "transitions.csv", tr);
  write_table(dir / "tables" / "refine.csv", t);
}

}  // namespace

TEST(ReproReport, RefinedRhoJJudgesF1AndF3Again) {
  // Loops at rho = 0.78 only: below the stage estimate 0.80 by 0.02, so F1 fails ...
  Synth l = make_linear2d();
  l.b1_below = 0.02;
  l.b1_below_from = 0.775;
  Set set = write_set("refined", make_hertz2d(), l, make_hertz3d());
  EXPECT_EQ(verdict_of(run_report(set), "F1"), "does not hold");
  // ... and holds with the refined rho_J 0.789, under which 0.78 is no longer "below jamming" (rho < rho_J - 0.01).
  write_refined(set.root / "refined-l", "2d-linear", 500, {0.7880, 0.7890, 0.7895, 0.7885});
  // A refined set of another size does not apply to the main system.
  write_refined(set.root / "refined-l-paper", "2d-linear", 2000, {0.7700, 0.7710}, 0.76, 0.78);
  const std::string base = set.args;
  set.args = base + " --refined 2d-linear=" + shell_quote((set.root / "refined-l").string()) +
             " --refined 2d-linear=" + shell_quote((set.root / "refined-l-paper").string());
  const std::string md = run_report(set);
  EXPECT_EQ(verdict_of(md, "F1"), "holds");
  EXPECT_EQ(verdict_of(md, "F3"), "holds");
  EXPECT_NE(md.find("### ρ_J at the sub-stage resolution"), std::string::npos);
  EXPECT_NE(md.find("| 2d-linear | 500 | 4 of 4 | [0.780, 0.800] | 0.50 → 3.10 | 0.0025 | **0.7887 ± 0.0003** | 0.0006 "
                    "| 0.7880 – 0.7895 | 0.800 | 3 of 4 (the others unjammed up to ρ = 0.8200) | 0.7915 ± 0.0003 | "
                    "0.834 |"),
            std::string::npos)
      << md.substr(md.find("### ρ_J at the sub-stage"), 3000);
  EXPECT_NE(md.find("| 2d-linear | 0.789 (refined) |"), std::string::npos);
  EXPECT_EQ(md.find("| 2d-hertz | 0.800 (refined) |"), std::string::npos);
  // The headline table leads with the refined rho_J where the system has one, the stage estimate beside it.
  EXPECT_NE(md.find("| 2d-linear | ρ_J | **0.7887 ± 0.0003** (refined, ± its standard error over realizations; "
                    "stage estimate 0.800 in the stage bracket [0.780, 0.800]"),
            std::string::npos)
      << md.substr(md.find("| 2d-linear | ρ_J |"), 400);
  EXPECT_NE(md.find("| 2d-hertz | ρ_J | 0.800 ± "), std::string::npos);
  EXPECT_NE(md.find("(stage estimate, its ± blind to the stage spacing Δρ = 0.02"), std::string::npos);
  EXPECT_NE(md.find("--refined 2d-linear="), std::string::npos);  // in the regenerate command
  // Without --refined the section says it is not measured.
  set.args = base;
  EXPECT_NE(run_report(set).find("Not measured for the data on this page"), std::string::npos);
  // Steps that never jam (as in the 4000-sphere runs) are said so.
  write_refined(set.root / "refined-none", "2d-linear", 500, {0.7880, 0.7890}, 0.78, 0.80, false);
  set.args = base + " --refined 2d-linear=" + shell_quote((set.root / "refined-none").string());
  EXPECT_NE(run_report(set).find("| 0 of 2 (none jammed; unjammed up to ρ = 0.8200) | — |"), std::string::npos);
}

TEST(ReproReport, BadRefinedSetIsAOneLineError) {
  const Set good = write_set("refined-bad", make_hertz2d(), make_linear2d(), make_hertz3d());
  struct Case {
    std::string why;
    std::function<void(const fs::path&)> make;
  };
  const std::vector<Case> cases = {
      {"rho_J outside", [](const fs::path& d) { write_refined(d, "2d-linear", 500, {0.7950, 0.8050}); }},
      {"preset", [](const fs::path& d) { write_refined(d, "2d-hertz", 500, {0.79}); }},
      {"refine.csv", [](const fs::path& d) {
         write_refined(d, "2d-linear", 500, {0.79});
         fs::remove(d / "tables" / "refine.csv");
       }}};
  for (const auto& c : cases) {
    Set set = good;
    const fs::path dir = set.root / ("bad-" + std::to_string(&c - cases.data()));
    c.make(dir);
    set.args += " --refined 2d-linear=" + shell_quote(dir.string());
    std::string err;
    int code = 0;
    fs::remove(set.root / "docs" / "reproduction.md");
    EXPECT_TRUE(run_report(set, &err, &code).empty());
    EXPECT_EQ(code, 2) << c.why;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.why << ": " << err;
    EXPECT_NE(err.find(c.why), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(set.root / "docs" / "reproduction.md")) << c.why;
  }
}
