// The paper's qualitative findings (Secs. III-V) as computable criteria on
// the ensemble tables, kept as one table of rules (finding_rules()). Each
// finding states its criterion, the numbers that decided it and a verdict.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "report.hpp"

namespace forcenet::report {

enum class Verdict { holds, fails, unmeasurable };

inline const char* verdict_text(Verdict v) {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::fails: return "does not hold";
    case Verdict::unmeasurable: return "not measurable here";
  }
  return "";
}

struct Finding {
  std::string id;         // "F1", ...
  std::string title;      // the claim in a few words
  std::string paper;      // what the paper says, and where
  std::string criterion;  // the computable criterion
  std::string evidence;   // markdown (lines and tables)
  Verdict verdict = Verdict::unmeasurable;
  std::string reason;     // when it does not hold or cannot be measured: the likely reason
};

// What a criterion found: a table (one row per system, threshold, ...) and a
// note after it, or only the note.
struct Evidence {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // markdown
  std::string markdown() const;
};

struct Criteria;

struct Judgement {
  Evidence evidence;
  Verdict verdict = Verdict::unmeasurable;
  std::string reason;  // when it does not hold or cannot be measured: the likely reason
};

// One finding as data: what the paper claims, and how the tables decide it.
struct FindingRule {
  const char* id;
  const char* title;
  const char* paper;                            // the paper's words, and where
  std::string (*criterion)(const Criteria& c);  // the criterion, with its parameters filled in
  Judgement (*judge)(const std::vector<System>& systems, const Criteria& c);
};

// The criteria's fixed parameters (stated in the report next to every verdict).
struct Criteria {
  double below_gap = 0.01;      // "below jamming": rho < rho_J - below_gap
  double near = 0.03;           // "near jamming": |rho - rho_J| <= near
  double beyond = 0.05;         // "well beyond jamming": rho >= rho_J + beyond
  double b1_zero = 0.005;       // B1/N counted as zero below this
  double b1_rise = 10;          // B1/N at rho_max at least this many times the value below jamming
  double b2_zero = 0.001;       // B2/N (and TP2/N) counted as zero below this
  double peak_ratio = 1.5;      // a peak exceeds the mean of the later values by this factor
  double ridge_ratio = 0.5;     // linear ridge "insignificant": below this share of the 2D nonlinear one
  double majority = 0.8;        // share of thresholds / pairs for "consistently"
  double sp_band = 0.25;        // S_p "~ 1": within 1 +- sp_band
  double sp_mean_band = 0.1;    // and the mean within 1 +- sp_mean_band
  double small_cluster = 0.5;   // N_per/N "small"
};

// F1 .. F15, in the order of the report.
std::span<const FindingRule> finding_rules();

// Every rule judged: its text and evidence as markdown.
std::vector<Finding> evaluate_findings(const std::vector<System>& systems, const Criteria& c);

// The same with `replacement` in place of the system of its name (a size
// check, a sensitivity setting); empty when `systems` has none of that name.
std::vector<Finding> evaluate_findings_with(std::vector<System> systems, System replacement, const Criteria& c);

// The B2 section: flag complex against 2-skeleton for the 3D system.
struct B2Summary {
  bool present = false;         // a 3D system with B2 columns
  std::string table;            // markdown: rho, B2_N, B2_skel_N, TP2_N, TP2_skel_N
  std::string evidence;         // the criterion applied to both complexes
  Verdict flag = Verdict::unmeasurable;
  Verdict skeleton = Verdict::unmeasurable;
  Verdict flag_tp = Verdict::unmeasurable;
  Verdict skeleton_tp = Verdict::unmeasurable;
};
B2Summary evaluate_b2(const std::vector<System>& systems, const Criteria& c);

}  // namespace forcenet::report
