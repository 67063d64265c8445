// The qualitative findings of the paper as one table (kRules below): each
// row is the finding's id, title and the paper's words, a function that
// states the criterion, and one that judges it on the tables, returning its
// evidence rows and verdict. Only stages under F_max (System::shown) enter,
// as the paper shows only those.
#include "findings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "format.hpp"

namespace forcenet::report {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

const System* find(const std::vector<System>& v, const std::string& name) {
  for (const auto& s : v)
    if (s.name == name) return &s;
  return nullptr;
}

double rho(const System& s, std::size_t row) { return s.stages.at(row, "rho"); }
long stage_of(const System& s, std::size_t row) { return std::lround(s.stages.at(row, "stage")); }

template <class Pred>
std::vector<std::size_t> shown_where(const System& s, Pred pred) {
  std::vector<std::size_t> out;
  for (std::size_t r : s.shown)
    if (pred(rho(s, r))) out.push_back(r);
  return out;
}

double combine_se(double a, double b) {
  if (!std::isfinite(a) && !std::isfinite(b)) return nan;
  const double x = std::isfinite(a) ? a : 0;
  const double y = std::isfinite(b) ? b : 0;
  return std::sqrt(x * x + y * y);
}

std::string se_col(const std::string& column) { return column + "_se"; }

double se_at(const Table& t, std::size_t row, const std::string& column) {
  return t.has(se_col(column)) ? t.at(row, se_col(column)) : nan;
}

// Linear interpolation of a stage column at rho = x over the shown stages;
// NaN outside their range.
double interp(const System& s, const std::string& column, double x) {
  if (s.shown.empty()) return nan;
  for (std::size_t k = 0; k + 1 < s.shown.size(); ++k) {
    const double x0 = rho(s, s.shown[k]), x1 = rho(s, s.shown[k + 1]);
    if (x >= x0 && x <= x1) {
      const double y0 = s.stages.at(s.shown[k], column), y1 = s.stages.at(s.shown[k + 1], column);
      if (x1 == x0) return y0;
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  }
  if (s.shown.size() == 1 && x == rho(s, s.shown[0])) return s.stages.at(s.shown[0], column);
  return nan;
}

std::optional<std::size_t> threshold_index(const System& s, double f) {
  for (std::size_t k = 0; k < s.f_th.size(); ++k)
    if (std::abs(s.f_th[k] - f) < 1e-6) return k;
  return std::nullopt;
}

std::optional<std::size_t> trow(const System& s, std::size_t stage_row, std::size_t k) {
  auto it = s.threshold_row.find(stage_of(s, stage_row));
  if (it == s.threshold_row.end()) return std::nullopt;
  auto jt = it->second.find(k);
  if (jt == it->second.end()) return std::nullopt;
  return jt->second;
}

std::string missing_systems(const std::vector<System>& v, std::initializer_list<const char*> names) {
  std::string out;
  for (const char* n : names)
    if (!find(v, n)) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

Judgement missing_tables(const std::string& missing) {
  Judgement j;
  j.verdict = Verdict::unmeasurable;
  j.evidence.note = "The tables of " + missing + " were not given.\n";
  j.reason = "system(s) missing from this report: " + missing + ".";
  return j;
}

const char* yes_no(bool b) { return b ? "yes" : "no"; }

// The rho_J F1 and F3 are judged on: the refined one where the page has it.
double jam(const System& s) { return s.rho_j_refined ? *s.rho_j_refined : s.rho_j; }
std::string jam_text(const System& s, int digits) {
  return fixed(jam(s), digits) + (s.rho_j_refined ? " (refined)" : "");
}

// --- F1: B1/N = 0 below jamming, rising after ---------------------------------------

std::string b1_below_jamming_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "For every system, at F_th = 0 (stages.csv `B1_N`): the largest B1/N over the stages with ρ < ρ_J − "
     << fixed(c.below_gap, 2) << " is below " << general(c.b1_zero) << ", and B1/N at the largest shown ρ is at least "
     << general(c.b1_rise) << " times that bound (≥ " << general(c.b1_rise * c.b1_zero) << ") and at least "
     << general(c.b1_rise) << " times the largest value below jamming. ρ_J is the refined one (sub-stage "
        "resolution) where the page has it.";
  return cr.str();
}

Judgement b1_below_jamming(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  Evidence& ev = j.evidence;
  ev.columns = {"system", "ρ_J", "stages below", "max B1/N below (ρ)", "B1/N at ρ_max (ρ)", "zero below", "rises"};
  bool all = true, any = false, unmeas = false;
  std::ostringstream why;  // the measured reason: where below jamming the loops are
  for (const auto& s : v) {
    const auto below = shown_where(s, [&](double r) { return r < jam(s) - c.below_gap; });
    if (s.shown.empty() || below.empty()) {
      ev.rows.push_back({s.name, jam_text(s, 3), "0", "—", "—", "—", "—"});
      unmeas = true;
      continue;
    }
    any = true;
    std::size_t arg = below[0];
    for (std::size_t r : below)
      if (s.stages.at(r, "B1_N") > s.stages.at(arg, "B1_N")) arg = r;
    const double mb = s.stages.at(arg, "B1_N");
    const std::size_t top = s.shown.back();
    const double tb = s.stages.at(top, "B1_N");
    const bool zero = mb < c.b1_zero;
    const bool rises = tb >= c.b1_rise * c.b1_zero && tb >= c.b1_rise * mb;
    all = all && zero && rises;
    if (!zero) {
      // The stages below with loops (B1/N at the bound or above), the lowest of
      // them, and B1/N at the stage before it: how far under rho_J the loops
      // begin, against the stage spacing. `below` is in rho order (shown is).
      std::size_t with = 0, k_first = below.size();
      for (std::size_t k = 0; k < below.size(); ++k)
        if (s.stages.at(below[k], "B1_N") >= c.b1_zero) {
          ++with;
          k_first = std::min(k_first, k);
        }
      const std::size_t first = below[k_first];
      why << s.name << ": B1/N reaches " << general(c.b1_zero) << " at " << with << " of its " << below.size()
          << " stages below, from ρ = " << fixed(rho(s, first), 3) << ", " << fixed(jam(s) - rho(s, first), 3)
          << " under ρ_J = " << fixed(jam(s), 3);
      if (k_first > 0)
        why << " (at the stage before, ρ = " << fixed(rho(s, below[k_first - 1]), 3) << ", it is "
            << fixed(s.stages.at(below[k_first - 1], "B1_N"), 4) << ")";
      const std::size_t last = below.size() - k_first;  // the stages below from the first with loops up to rho_J
      if (last == 1)
        why << "; so the loops are in the last stage before ρ_J";
      else
        why << "; so the loops are in the last " << last << " stages before ρ_J" << (with == last ? ", every one of them" : "");
      why << ". ";
    }
    if (!rises)
      why << s.name << ": B1/N at its largest shown ρ is " << fixed(tb, 4) << ", under " << general(c.b1_rise)
          << " times the bound or the value below jamming. ";
    ev.rows.push_back({s.name, jam_text(s, 3), std::to_string(below.size()),
                       pm(mb, se_at(s.stages, arg, "B1_N"), 4) + " (" + fixed(rho(s, arg), 3) + ")",
                       pm(tb, se_at(s.stages, top, "B1_N"), 4) + " (" + fixed(rho(s, top), 3) + ")", yes_no(zero),
                       yes_no(rises)});
  }
  if (!any || unmeas) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system has no shown stage below ρ_J − " + fixed(c.below_gap, 2) + " (ρ_J at the edge of the data).";
  } else if (all) {
    j.verdict = Verdict::holds;
  } else {
    j.verdict = Verdict::fails;
    j.reason = why.str() + "The stages are Δρ = 0.02 apart and \"below jamming\" starts " + fixed(c.below_gap, 2) +
               " under ρ_J: the verdict turns on how many stages just before ρ_J already have loops.";
    bool refined_all = true;
    for (const auto& s : v) refined_all = refined_all && s.rho_j_refined.has_value();
    if (refined_all) j.reason += " Every ρ_J here is the refined one, so this is not a matter of the stage spacing.";
  }
  return j;
}

// --- F1b: B1/N larger in 3D --------------------------------------------------------------

std::string b1_larger_3d_criterion(const Criteria&) {
  return "B1/N at F_th = 0 at the largest shown ρ of 3d-hertz exceeds that of each 2D system by more than twice "
         "the combined standard error.";
}

Judgement b1_larger_3d(const std::vector<System>& v, const Criteria&) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  const System& d3 = *find(v, "3d-hertz");
  if (d3.shown.empty()) return missing_tables("3d-hertz (no shown stage)");
  const std::size_t t3 = d3.shown.back();
  const double b3 = d3.stages.at(t3, "B1_N"), s3 = se_at(d3.stages, t3, "B1_N");
  Evidence& ev = j.evidence;
  ev.columns = {"system", "ρ_max shown", "B1/N there", "3D larger by > 2 se"};
  ev.rows.push_back({"3d-hertz", fixed(rho(d3, t3), 3), pm(b3, s3, 4), ""});
  bool all = true;
  std::vector<std::string> short_of;
  for (const char* n : {"2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    if (s.shown.empty()) return missing_tables(std::string(n) + " (no shown stage)");
    const std::size_t t = s.shown.back();
    const double b = s.stages.at(t, "B1_N"), se = se_at(s.stages, t, "B1_N");
    const double tol = 2 * combine_se(s3, se);
    const bool larger = b3 - b > (std::isfinite(tol) ? tol : 0);
    all = all && larger;
    if (!larger)
      short_of.push_back(std::string(n) + "'s " + fixed(b, 4) + " at ρ = " + fixed(rho(s, t), 3) + " (difference " +
                         fixed(b3 - b, 4) + ", twice the combined standard error " + fixed(tol, 4) + ")");
    ev.rows.push_back({n, fixed(rho(s, t), 3), pm(b, se, 4), yes_no(larger)});
  }
  j.verdict = all ? Verdict::holds : Verdict::fails;
  if (!all)
    j.reason = "B1/N of 3d-hertz at its largest shown ρ (" + fixed(b3, 4) + " at ρ = " + fixed(rho(d3, t3), 3) +
               ") is not above " + join(short_of, " nor ") +
               " by the margin: each system is compared at its own largest shown ρ, which the range rule sets.";
  return j;
}

// --- F3: B0/N ridge near rho_J for the nonlinear systems, not the linear one ---------------

struct Ridge {
  std::size_t thresholds = 0, present = 0;
  double mean_height = nan;
  std::vector<std::vector<std::string>> rows;
  std::string misses;  // the measured reason: why each threshold without a ridge has none
  double worst_excess = 0;  // the largest distance of a missed maximum beyond the window
  bool other_miss = false;  // a miss that is not (only) outside the window
};

Ridge ridge_of(const System& s, const Criteria& c) {
  Ridge out;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.f_th.size(); ++k) {
    if (s.f_th[k] >= 0.5 - 1e-9) continue;
    std::optional<std::size_t> best;
    double best_v = -1;
    std::size_t best_stage_row = 0;
    for (std::size_t r : s.shown) {
      auto t = trow(s, r, k);
      if (!t) continue;
      const double b = s.thresholds.at(*t, "B0_N");
      if (std::isfinite(b) && b > best_v) {
        best_v = b;
        best = t;
        best_stage_row = r;
      }
    }
    if (!best || s.shown.empty()) continue;
    auto last = trow(s, s.shown.back(), k);
    if (!last) continue;
    ++out.thresholds;
    const double end = s.thresholds.at(*last, "B0_N");
    const double height = best_v - end;
    const double se = se_at(s.thresholds, *best, "B0_N");
    const double r_peak = rho(s, best_stage_row);
    const bool near = std::abs(r_peak - jam(s)) <= c.near + 1e-12;
    const bool interior = best_stage_row != s.shown.back();
    const bool significant = height > 2 * (std::isfinite(se) ? se : 0) && height > 0;
    const bool present = near && interior && significant;
    if (present) ++out.present;
    else {
      std::ostringstream m;
      m << (out.misses.empty() ? "" : "; ") << "at F_th = " << fixed(s.f_th[k], 2) << " the maximum is at ρ = "
        << fixed(r_peak, 3);
      if (!near) out.worst_excess = std::max(out.worst_excess, std::abs(r_peak - jam(s)) - c.near);
      if (!interior || !significant) out.other_miss = true;
      if (!near)
        m << ", " << fixed(std::abs(r_peak - jam(s)), 3) << " from ρ_J = " << jam_text(s, 3) << " (the window is ±"
          << fixed(c.near, 2) << ")";
      if (!interior) m << ", the last shown stage";
      if (!significant) m << ", with a height under twice its standard error";
      out.misses += m.str();
    }
    sum += height;
    ++n;
    out.rows.push_back({s.name, fixed(s.f_th[k], 2), fixed(r_peak, 3), pm(best_v, se, 4), fixed(end, 4),
                        fixed(height, 4), yes_no(near), yes_no(present)});
  }
  if (n > 0) out.mean_height = sum / static_cast<double>(n);
  return out;
}

std::string b0_ridge_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "For each F_th < 0.5 (thresholds.csv `B0_N`), take the maximum of B0/N over the shown stages. A ridge is present "
        "at that F_th when the maximum lies within ±"
     << fixed(c.near, 2)
     << " of ρ_J, is not at the last shown stage, and its height over B0/N at the largest shown ρ exceeds twice its "
        "standard error. Holds when each nonlinear system (2d-hertz, 3d-hertz) has a ridge at ≥ "
     << fixed(100 * c.majority, 0) << " % of these thresholds, and the mean height of 2d-linear is below "
     << fixed(100 * c.ridge_ratio, 0) << " % of that of 2d-hertz (\"insignificant\"). ρ_J is the refined one "
        "(sub-stage resolution) where the page has it.";
  return cr.str();
}

Judgement b0_ridge(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  j.evidence.columns = {"system", "F_th", "ρ at max", "max B0/N", "B0/N at ρ_max", "height",
                        "within ±" + fixed(c.near, 2) + " of ρ_J", "ridge"};
  const Ridge h = ridge_of(*find(v, "2d-hertz"), c);
  const Ridge l = ridge_of(*find(v, "2d-linear"), c);
  const Ridge d = ridge_of(*find(v, "3d-hertz"), c);
  for (const Ridge* x : {&h, &l, &d}) j.evidence.rows.insert(j.evidence.rows.end(), x->rows.begin(), x->rows.end());
  auto share = [](const Ridge& r) { return r.thresholds ? static_cast<double>(r.present) / static_cast<double>(r.thresholds) : 0.0; };
  const bool h_ok = h.thresholds > 0 && share(h) >= c.majority - 1e-12;
  const bool d_ok = d.thresholds > 0 && share(d) >= c.majority - 1e-12;
  const bool l_small = std::isfinite(l.mean_height) && std::isfinite(h.mean_height) && h.mean_height > 0 &&
                       l.mean_height < c.ridge_ratio * h.mean_height;
  std::ostringstream ev;
  ev << "Ridge at " << h.present << "/" << h.thresholds << " thresholds (2d-hertz), " << d.present << "/"
     << d.thresholds << " (3d-hertz), " << l.present << "/" << l.thresholds
     << " (2d-linear). Mean height over F_th < 0.5: 2d-hertz " << fixed(h.mean_height, 4) << ", 2d-linear "
     << fixed(l.mean_height, 4) << " (ratio " << fixed(h.mean_height > 0 ? l.mean_height / h.mean_height : nan, 2)
     << "), 3d-hertz " << fixed(d.mean_height, 4) << ".\n";
  j.evidence.note = ev.str();
  if (h.thresholds == 0 || l.thresholds == 0 || d.thresholds == 0) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "no threshold below 0.5 in a table.";
  } else {
    j.verdict = h_ok && d_ok && l_small ? Verdict::holds : Verdict::fails;
    if (j.verdict == Verdict::fails) {
      // Measured: where each nonlinear system's maximum lies at the thresholds
      // that lack a ridge, and the linear system's height against 2d-hertz's.
      std::string parts;
      if (!h_ok) parts += "2d-hertz has a ridge at " + std::to_string(h.present) + " of " + std::to_string(h.thresholds) +
                          " thresholds: " + h.misses + ". ";
      if (!d_ok) parts += "3d-hertz has a ridge at " + std::to_string(d.present) + " of " + std::to_string(d.thresholds) +
                          " thresholds: " + d.misses + ". ";
      if (!l_small)
        parts += "The linear ridge is " + fixed(h.mean_height > 0 ? l.mean_height / h.mean_height : nan, 2) +
                 " of the 2d-hertz one, not under " + fixed(c.ridge_ratio, 2) + ". ";
      const double step = 0.02;  // the protocol's delta rho (paper)
      if (l_small && !h.other_miss && !d.other_miss && std::max(h.worst_excess, d.worst_excess) < step)
        parts += "So every maximum is a significant peak before the last stage, and those that miss lie outside the "
                 "window around ρ_J by " + fixed(std::max(h.worst_excess, d.worst_excess), 3) +
                 " at most, less than the stage spacing Δρ = 0.02: the ridge is there, one stage off the window.";
      j.reason = parts;
    }
  }
  return j;
}

// --- S_p near 1 (F4 and F15) -------------------------------------------------------------

struct SpNearOne {
  bool measurable = false;  // some S_p != 0 among the entries
  bool fine = false;        // mean within 1 ± sp_mean_band, and the majority within 1 ± sp_band
  bool short_paths = false, complex_clusters = false;  // why not: mean below 1, or at least 1
  // The measured reason: the mean size <s> of the clusters over the same
  // entries (thresholds.csv S_plain_N x N), and the S_p that open paths (trees:
  // e = s - 1 edges) of that size would have, 1 - 1/<s>, averaged alike.
  double mean_size = std::numeric_limits<double>::quiet_NaN();
  double tree_sp = std::numeric_limits<double>::quiet_NaN();
  double mean_sp = std::numeric_limits<double>::quiet_NaN();
  // The same entries under the other readings of the rattler rule
  // (thresholds.csv Sp_iterated, Sp_per_threshold, Sp_without_pairs, when the
  // data have them): the mean of the non-zero values and their number.
  std::array<double, 3> reading_mean{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::quiet_NaN()};
  std::array<std::size_t, 3> reading_count{0, 0, 0};
  bool has_readings = false;
};

// The columns of SpNearOne::reading_mean and how the page names them.
constexpr std::array<const char*, 3> kSpReadings = {"Sp_iterated", "Sp_per_threshold", "Sp_without_pairs"};
constexpr std::array<const char*, 3> kSpReadingNames = {"rattlers removed until none is left",
                                                        "rattlers decided at each F_th",
                                                        "two-particle clusters left out"};

// S_p of one system over the stages `rows` and the thresholds `keep` accepts,
// where S_p != 0 (0: fewer than half the realizations have a cluster); adds
// the system's evidence row.
template <class Keep>
SpNearOne sp_near_one(const System& s, const std::string& name, const std::vector<std::size_t>& rows, Keep keep,
                      const Criteria& c, Evidence& ev) {
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo, size_sum = 0, tree_sum = 0;
  std::size_t count = 0, inside = 0, sized = 0;
  SpNearOne out;
  out.has_readings = std::all_of(kSpReadings.begin(), kSpReadings.end(), [&](const char* n) { return s.thresholds.has(n); });
  std::array<double, 3> reading_sum{0, 0, 0};
  for (std::size_t r : rows)
    for (std::size_t k = 0; k < s.f_th.size(); ++k) {
      if (!keep(s.f_th[k])) continue;
      auto t = trow(s, r, k);
      if (!t) continue;
      // The other readings over the same (stage, F_th), each where it is not 0.
      if (out.has_readings)
        for (std::size_t q = 0; q < kSpReadings.size(); ++q) {
          const double v = s.thresholds.at(*t, kSpReadings[q]);
          if (!std::isfinite(v) || v == 0) continue;
          reading_sum[q] += v;
          ++out.reading_count[q];
        }
      const double sp = s.thresholds.at(*t, "Sp");
      if (!std::isfinite(sp) || sp == 0) continue;
      ++count;
      sum += sp;
      lo = std::min(lo, sp);
      hi = std::max(hi, sp);
      if (std::abs(sp - 1) <= c.sp_band) ++inside;
      const double size = s.thresholds.has("S_plain_N") ? s.thresholds.at(*t, "S_plain_N") * s.particles : 0;
      if (std::isfinite(size) && size >= 1) {
        size_sum += size;
        tree_sum += 1 - 1 / size;
        ++sized;
      }
    }
  for (std::size_t q = 0; q < kSpReadings.size(); ++q)
    if (out.reading_count[q] > 0) out.reading_mean[q] = reading_sum[q] / static_cast<double>(out.reading_count[q]);
  if (count == 0) {
    ev.rows.push_back({name, "0", "—", "—", "—", "—", "—", "—"});
    return out;
  }
  if (sized > 0) {
    out.mean_size = size_sum / static_cast<double>(sized);
    out.tree_sp = tree_sum / static_cast<double>(sized);
  }
  out.measurable = true;
  const double mean = sum / static_cast<double>(count);
  const double share = static_cast<double>(inside) / static_cast<double>(count);
  out.fine = std::abs(mean - 1) <= c.sp_mean_band && share >= c.majority - 1e-12;
  if (!out.fine) (mean < 1 ? out.short_paths : out.complex_clusters) = true;
  out.mean_sp = mean;
  ev.rows.push_back({name, std::to_string(count), fixed(mean, 3), fixed(lo, 3), fixed(hi, 3), fixed(share, 2),
                     fixed(out.mean_size, 2), fixed(out.tree_sp, 3)});
  return out;
}

// The other readings of the rattler rule over the same entries (when the data
// have them): which of them, if any, brings every system's mean S_p within
// the band around 1 that the criterion asks of the mean.
std::string sp_readings_text(const std::vector<std::pair<std::string, SpNearOne>>& sps, const Criteria& c) {
  std::ostringstream r;
  bool any = false;
  std::array<bool, 3> near{true, true, true};
  std::vector<std::string> without;  // measurable systems whose data have no such columns
  for (const auto& [name, sp] : sps) {
    if (!sp.measurable) continue;
    if (!sp.has_readings) {
      without.push_back(name);
      continue;
    }
    r << (any ? "; " : " Under the other readings of the rattler rule (thresholds.csv Sp_iterated, Sp_per_threshold, "
                       "Sp_without_pairs), mean S_p over the same entries where it is not 0: ")
      << name;
    for (std::size_t q = 0; q < kSpReadings.size(); ++q) {
      r << (q ? ", " : " ") << kSpReadingNames[q] << " ";
      if (sp.reading_count[q] == 0) {
        r << "no value";
        near[q] = false;
      } else {
        r << fixed(sp.reading_mean[q], 3) << " (" << sp.reading_count[q] << ")";
        near[q] = near[q] && std::abs(sp.reading_mean[q] - 1) <= c.sp_mean_band;
      }
    }
    any = true;
  }
  if (!any) return {};
  std::vector<std::string> good;
  for (std::size_t q = 0; q < kSpReadings.size(); ++q)
    if (near[q]) good.push_back(kSpReadingNames[q]);
  if (!without.empty()) {
    r << " (";
    for (std::size_t k = 0; k < without.size(); ++k) r << (k ? ", " : "") << without[k];
    r << ": not in " << (without.size() == 1 ? "its" : "their") << " data, which predate these columns)";
  }
  const std::string where = without.empty() ? "in every system" : "in every system that has them";
  r << ". ";
  if (good.empty()) r << "None of them gives a mean S_p within 1 ± " << fixed(c.sp_mean_band, 2) << " " << where << ".";
  else {
    r << "Within 1 ± " << fixed(c.sp_mean_band, 2) << " " << where << ": ";
    for (std::size_t k = 0; k < good.size(); ++k) r << (k ? "; " : "") << good[k];
    r << " (the mean alone: the share criterion is not applied to these readings).";
  }
  return r.str();
}

// The measured part of the reason of F4 and F15: systems whose S_p is what
// open paths of their measured cluster size give (within the band).
std::string tree_reason(const std::vector<std::pair<std::string, SpNearOne>>& sps, const Criteria& c) {
  std::ostringstream r;
  bool any = false;
  for (const auto& [name, sp] : sps) {
    if (!sp.measurable || sp.fine || !std::isfinite(sp.tree_sp)) continue;
    r << (any ? "; " : " Measured: ") << name << " ⟨s⟩ = " << fixed(sp.mean_size, 2) << " particles, 1 − 1/⟨s⟩ = "
      << fixed(sp.tree_sp, 3) << " against S_p = " << fixed(sp.mean_sp, 3)
      << (std::abs(sp.tree_sp - sp.mean_sp) <= c.sp_mean_band ? " (open paths of the measured size)" : " (not open paths alone)");
    any = true;
  }
  if (any)
    r << ". Where S_p matches 1 − 1/⟨s⟩, the clusters are open paths as the paper says, and S_p is below 1 only "
         "because they are short; S_p ≈ 1 would need paths of ten or more particles (1 − 1/⟨s⟩ ≥ 0.9).";
  r << sp_readings_text(sps, c);
  return r.str();
}

// --- F4: S_p ~ 1 below jamming (2D) ---------------------------------------------------------

std::string sp_below_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "For 2d-hertz and 2d-linear, over every (stage, F_th) with ρ < ρ_J − " << fixed(c.below_gap, 2)
     << " where S_p ≠ 0 (thresholds.csv `Sp`; 0 means \"at least half the realizations have no cluster\"): the mean S_p "
        "lies within 1 ± "
     << fixed(c.sp_mean_band, 2) << " and at least " << fixed(100 * c.majority, 0) << " % of the values lie within 1 ± "
     << fixed(c.sp_band, 2) << ".";
  return cr.str();
}

Judgement sp_below(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "values", "mean S_p", "min", "max", "share within 1 ± " + fixed(c.sp_band, 2),
                "mean cluster size ⟨s⟩ (particles)", "S_p of open paths of that size, 1 − 1/⟨s⟩"};
  bool all = true, measurable = true, any_short = false, any_complex = false;
  std::vector<std::pair<std::string, SpNearOne>> sps;
  for (const char* n : {"2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    const auto below = shown_where(s, [&](double r) { return r < s.rho_j - c.below_gap; });
    const SpNearOne sp = sp_near_one(s, n, below, [](double) { return true; }, c, ev);
    sps.emplace_back(n, sp);
    if (!sp.measurable) {
      measurable = false;
      continue;
    }
    all = all && sp.fine;
    any_short = any_short || sp.short_paths;
    any_complex = any_complex || sp.complex_clusters;
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "no cluster below jamming in at least half the realizations at any threshold (S_p = 0 throughout).";
  } else {
    j.verdict = all ? Verdict::holds : Verdict::fails;
    if (any_complex)
      j.reason = "below jamming some clusters are more complex than open paths (mean S_p ≥ 1). ";
    if (any_short)
      j.reason += "S_p in [0.5, 1) is the range of open paths (a two-particle cluster has 0.5, a path of N_L particles "
                 "(N_L − 1)/N_L); values near its lower end mean that the clusters below jamming are short paths of two "
                 "or three particles — which the paper's description (open paths) allows but its \"S_p ≈ 1\" does "
                 "not.";
    if (!all) j.reason += tree_reason(sps, c);
  }
  return j;
}

// --- F5 / F6: S_p linear against nonlinear at the same rho ----------------------------------

struct SpPairs {
  std::size_t pairs = 0, linear_larger = 0;
  double mean_diff = nan, se_diff = nan;
  // What the pairs measure besides S_p, for the reason: the mean difference
  // (linear minus nonlinear) of the stages' Z over the paired stages, and of
  // the open-path S_p of each pair's cluster sizes, 1 - 1/<s> (S_plain_N x N).
  std::size_t stages = 0, sized = 0;
  double z_diff = nan, tree_diff = nan;
};

// Pairs (same stage index = same target rho, same F_th in [lo, hi]) where both
// systems are on the same side of their own rho_J and both S_p are non-zero.
SpPairs sp_pairs(const System& lin, const System& hz, double lo, double hi, bool above, const Criteria& c) {
  SpPairs out;
  double sum = 0, var = 0, zsum = 0, tsum = 0;
  for (std::size_t rl : lin.shown) {
    const double tl = lin.stages.at(rl, "target_rho");
    std::optional<std::size_t> rh;
    for (std::size_t r : hz.shown)
      if (std::abs(hz.stages.at(r, "target_rho") - tl) < 1e-6) rh = r;
    if (!rh) continue;
    auto side = [&](const System& s, std::size_t r) {
      return above ? rho(s, r) > s.rho_j + c.below_gap : rho(s, r) < s.rho_j - c.below_gap;
    };
    if (!side(lin, rl) || !side(hz, *rh)) continue;
    const std::size_t before = out.pairs;
    for (std::size_t kl = 0; kl < lin.f_th.size(); ++kl) {
      const double fth = lin.f_th[kl];
      if (fth < lo - 1e-9 || fth > hi + 1e-9) continue;
      auto kh = threshold_index(hz, fth);
      if (!kh) continue;
      auto a = trow(lin, rl, kl);
      auto b = trow(hz, *rh, *kh);
      if (!a || !b) continue;
      const double sl = lin.thresholds.at(*a, "Sp"), sh = hz.thresholds.at(*b, "Sp");
      if (!std::isfinite(sl) || !std::isfinite(sh) || sl == 0 || sh == 0) continue;
      ++out.pairs;
      if (sl > sh) ++out.linear_larger;
      sum += sl - sh;
      const double e = combine_se(se_at(lin.thresholds, *a, "Sp"), se_at(hz.thresholds, *b, "Sp"));
      if (std::isfinite(e)) var += e * e;
      if (lin.thresholds.has("S_plain_N") && hz.thresholds.has("S_plain_N")) {
        const double zl = lin.thresholds.at(*a, "S_plain_N") * lin.particles;
        const double zh = hz.thresholds.at(*b, "S_plain_N") * hz.particles;
        if (std::isfinite(zl) && std::isfinite(zh) && zl >= 1 && zh >= 1) {
          tsum += (1 - 1 / zl) - (1 - 1 / zh);
          ++out.sized;
        }
      }
    }
    if (out.pairs > before) {
      const double zl = lin.stages.at(rl, "Z"), zh = hz.stages.at(*rh, "Z");
      if (std::isfinite(zl) && std::isfinite(zh)) {
        zsum += zl - zh;
        ++out.stages;
      }
    }
  }
  if (out.pairs > 0) {
    out.mean_diff = sum / static_cast<double>(out.pairs);
    out.se_diff = std::sqrt(var) / static_cast<double>(out.pairs);
  }
  if (out.stages > 0) out.z_diff = zsum / static_cast<double>(out.stages);
  if (out.sized > 0) out.tree_diff = tsum / static_cast<double>(out.sized);
  return out;
}

std::string sp_linear_vs_nonlinear_criterion(const Criteria& c, bool above) {
  const double lo = above ? 0.5 : 0.0, hi = above ? 1.5 : 1.0;
  std::ostringstream cr;
  cr << "Pairs of (stage, F_th) at the same target ρ and the same F_th ∈ [" << fixed(lo, 1) << ", " << fixed(hi, 1)
     << "], with both 2D systems " << (above ? "above ρ_J + " : "below ρ_J − ") << fixed(c.below_gap, 2)
     << " of their own ρ_J and both S_p ≠ 0: linear > nonlinear in at least " << fixed(100 * c.majority, 0)
     << " % of the pairs, and the mean difference exceeds twice its standard error (the pairs' standard errors "
        "combined as if independent).";
  return cr.str();
}

Judgement sp_linear_vs_nonlinear(const std::vector<System>& v, const Criteria& c, bool above) {
  Judgement j;
  const double lo = above ? 0.5 : 0.0, hi = above ? 1.5 : 1.0;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear"});
  if (!missing.empty()) return missing_tables(missing);
  const SpPairs p = sp_pairs(*find(v, "2d-linear"), *find(v, "2d-hertz"), lo, hi, above, c);
  std::ostringstream ev;
  ev << "Pairs: " << p.pairs << "; linear larger in " << p.linear_larger << " ("
     << fixed(p.pairs ? 100.0 * static_cast<double>(p.linear_larger) / static_cast<double>(p.pairs) : nan, 0)
     << " %); mean S_p(linear) − S_p(2d-hertz) = " << pm(p.mean_diff, p.se_diff, 3) << ".\n";
  j.evidence.note = ev.str();
  if (p.pairs == 0) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "no stage where both systems are on that side of jamming with clusters in half the realizations.";
    return j;
  }
  const bool ok = static_cast<double>(p.linear_larger) >= c.majority * static_cast<double>(p.pairs) - 1e-9 &&
                  p.mean_diff > 2 * (std::isfinite(p.se_diff) ? p.se_diff : 0);
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok) {
    std::ostringstream m;
    m << "S_p(linear) − S_p(2d-hertz) is " << pm(p.mean_diff, p.se_diff, 3) << " on average, and the linear one is "
      << "the larger in " << p.linear_larger << " of " << p.pairs << " pairs.";
    if (p.stages > 0) {
      m << " Measured over the same pairs: the non-rattler Z of the linear system minus the nonlinear one's, over "
        << p.stages << (p.stages == 1 ? " paired stage" : " paired stages") << ", is " << fixed(p.z_diff, 2);
      if (p.sized > 0)
        m << "; the S_p that open paths of each pair's measured cluster sizes would have (1 − 1/⟨s⟩) differs by "
          << fixed(p.tree_diff, 3) << " (linear minus nonlinear), against the S_p difference " << fixed(p.mean_diff, 3);
      m << ".";
      // Where the open-path S_p of the measured sizes has the sign of the S_p
      // difference and at least half its size, the cluster sizes account for it.
      if (p.sized > 0 && std::isfinite(p.tree_diff) && p.tree_diff * p.mean_diff > 0 &&
          std::abs(p.tree_diff) >= 0.5 * std::abs(p.mean_diff))
        m << " So S_p follows the cluster sizes: the system whose clusters are smaller has the lower S_p, and our "
             "linear clusters are "
          << (p.tree_diff < 0 ? "the smaller" : "the larger") << (above ? " beyond" : " below") << " jamming.";
    }
    j.reason = m.str();
  }
  return j;
}

// --- F7 / F8: the percolating cluster in 3D --------------------------------------------------

double nper_near_jamming(const System& s, const Criteria& c, std::size_t k, std::string* where) {
  double sum = 0;
  std::size_t n = 0;
  std::ostringstream w;
  for (std::size_t r : s.shown) {
    if (std::abs(rho(s, r) - s.rho_j) > c.near + 1e-12) continue;
    auto t = trow(s, r, k);
    if (!t) continue;
    const double x = s.thresholds.at(*t, "Nper_N");
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
    w << (n > 1 ? ", " : "") << fixed(rho(s, r), 3) << ": " << fixed(x, 3);
  }
  if (where) *where = w.str();
  return n ? sum / static_cast<double>(n) : nan;
}

// The measured reason of F7. At F_th = 0 a stage where every realization
// percolates and N_per/N = 1 - (rattler fraction) has every particle with a
// contact in the percolating cluster: the contact network is one piece.
std::string percolating_reason(const std::vector<System>& v, const Criteria& c, const double val[3]) {
  std::ostringstream r;
  r << "3d-hertz's percolating cluster holds " << fixed(val[0], 3) << " of the spheres near ρ_J on average (2D: "
    << fixed(val[1], 3) << ", " << fixed(val[2], 3) << "). ";
  std::size_t stages = 0, whole = 0;
  for (const char* n : {"3d-hertz", "2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    if (!s.stages.has("percolating_share") || !s.stages.has("rattler_fraction") || !s.stages.has("Nper_N")) continue;
    for (std::size_t row : s.shown) {
      if (std::abs(rho(s, row) - s.rho_j) > c.near + 1e-12) continue;
      if (s.stages.at(row, "percolating_share") < 1) continue;
      ++stages;
      if (std::abs(s.stages.at(row, "Nper_N") - (1 - s.stages.at(row, "rattler_fraction"))) < 0.005) ++whole;
    }
  }
  if (stages > 0)
    r << "At " << whole << " of the " << stages << " stages within ±" << fixed(c.near, 2)
      << " of ρ_J where every realization percolates (the three systems), N_per/N equals 1 − the rattler fraction "
         "within 0.005, i.e. the percolating cluster at F_th = 0 is every particle with a contact"
      << (whole == stages ? ": once our packings span the box, their contact network is one piece, in 3D as in 2D."
                          : ".");
  return r.str();
}

std::string percolating_small_near_jamming_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "At F_th = 0 (thresholds.csv `Nper_N`, defined where ≥ half the realizations percolate), the mean N_per/N over "
        "the shown stages within ±"
     << fixed(c.near, 2) << " of ρ_J: below " << fixed(c.small_cluster, 2)
     << " in 3d-hertz and below half of each 2D system's value; each 2D value at least " << fixed(c.small_cluster, 2)
     << ".";
  return cr.str();
}

Judgement percolating_small_near_jamming(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "mean N_per/N near ρ_J", "stages (ρ: N_per/N)"};
  double val[3];
  int i = 0;
  bool measurable = true;
  for (const char* n : {"3d-hertz", "2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    auto k = threshold_index(s, 0.0);
    std::string where;
    val[i] = k ? nper_near_jamming(s, c, *k, &where) : nan;
    if (!std::isfinite(val[i])) measurable = false;
    ev.rows.push_back({n, fixed(val[i], 3), where});
    ++i;
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system does not percolate in half its realizations near its ρ_J.";
    return j;
  }
  const bool ok = val[0] < c.small_cluster && val[0] < 0.5 * val[1] && val[0] < 0.5 * val[2] &&
                  val[1] >= c.small_cluster && val[2] >= c.small_cluster;
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok) j.reason = percolating_reason(v, c, val);
  return j;
}

std::string percolating_small_large_threshold_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "Over the shown stages and F_th > 2 where N_per/N is defined (≥ half the realizations percolate): the mean "
        "N_per/N of 3d-hertz is below "
     << fixed(c.small_cluster, 2)
     << " and below half the mean of each 2D system that percolates there (a 2D system that does not percolate at F_th > "
        "2 imposes nothing).";
  return cr.str();
}

Judgement percolating_small_large_threshold(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "entries", "mean N_per/N", "min", "max"};
  double mean[3];
  std::size_t count[3];
  int i = 0;
  for (const char* n : {"3d-hertz", "2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t m = 0;
    for (std::size_t r : s.shown)
      for (std::size_t k = 0; k < s.f_th.size(); ++k) {
        if (s.f_th[k] <= 2 + 1e-9) continue;
        auto t = trow(s, r, k);
        if (!t) continue;
        const double x = s.thresholds.at(*t, "Nper_N");
        if (!std::isfinite(x)) continue;
        sum += x;
        ++m;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    mean[i] = m ? sum / static_cast<double>(m) : nan;
    count[i] = m;
    ev.rows.push_back({n, std::to_string(m), fixed(mean[i], 3), fixed(m ? lo : nan, 3), fixed(m ? hi : nan, 3)});
    ++i;
  }
  if (count[0] == 0) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "3d-hertz never percolates at F_th > 2 in half its realizations, so there is no cluster to size.";
    return j;
  }
  bool ok = mean[0] < c.small_cluster;
  std::vector<std::string> why;
  if (!ok) why.push_back("not below " + fixed(c.small_cluster, 2));
  const char* names[3] = {"3d-hertz", "2d-hertz", "2d-linear"};
  for (int q = 1; q < 3; ++q)
    if (count[q] > 0 && !(mean[0] < 0.5 * mean[q])) {
      ok = false;
      why.push_back("not below half of " + std::string(names[q]) + "'s " + fixed(mean[q], 3));
    }
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok)
    j.reason = "3d-hertz's percolating cluster at F_th > 2 holds " + fixed(mean[0], 3) +
               " of the spheres on average over " + std::to_string(count[0]) + " (stage, threshold) entries: " +
               join(why, ", and ") + ".";
  return j;
}

// --- F9: PDF widths ------------------------------------------------------------------------------

struct PdfStats {
  double sd = nan, sd_se = nan, tail = nan, tail_se = nan, rho = nan;
};

PdfStats pdf_stats(const System& s) {
  PdfStats out;
  if (s.shown.empty()) return out;
  const std::size_t row = s.shown.back();
  const long stage = stage_of(s, row);
  out.rho = rho(s, row);
  const double above = s.stages.at(row, "pdf_above_share");
  std::vector<double> fm, w, we;
  double tail = 0, tail_var = 0;
  for (std::size_t r = 0; r < s.pdf.rows(); ++r) {
    if (std::lround(s.pdf.at(r, "stage")) != stage) continue;
    const double width = s.pdf.at(r, "f_hi") - s.pdf.at(r, "f_lo");
    const double d = s.pdf.at(r, "density");
    const double se = s.pdf.has("density_se") ? s.pdf.at(r, "density_se") : nan;
    if (!std::isfinite(d)) continue;
    fm.push_back(s.pdf.at(r, "f_mid"));
    w.push_back(d * width);
    we.push_back(std::isfinite(se) ? se * width : 0);
    if (s.pdf.at(r, "f_lo") >= 2 - 1e-9) {
      tail += d * width;
      tail_var += we.back() * we.back();
    }
  }
  double m = 0, mu = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    m += w[i];
    mu += fm[i] * w[i];
  }
  if (m <= 0) return out;
  mu /= m;
  double var = 0;
  for (std::size_t i = 0; i < w.size(); ++i) var += (fm[i] - mu) * (fm[i] - mu) * w[i];
  var /= m;
  out.sd = std::sqrt(var);
  // Error propagation with independent bins: d var / d w_i = ((f_i - mu)^2 - var) / M.
  double sv = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double g = ((fm[i] - mu) * (fm[i] - mu) - var) / m / (2 * out.sd);
    sv += g * g * we[i] * we[i];
  }
  out.sd_se = std::sqrt(sv);
  out.tail = tail + (std::isfinite(above) ? above : 0);
  out.tail_se = std::sqrt(tail_var);
  return out;
}

std::string pdf_width_criterion(const Criteria&) {
  return "From pdf.csv at the largest shown ρ of each system: the standard deviation of F/⟨F⟩ over the PDF's range "
         "[0, 6] (density × bin width as weights, renormalised) is ordered 2d-linear < 2d-hertz < 3d-hertz, each "
         "step larger than twice the combined standard error (propagated from `density_se`, bins taken as "
         "independent). The tail weight P(F > 2⟨F⟩) (bins above 2 plus `pdf_above_share`) is shown beside it.";
}

Judgement pdf_width(const std::vector<System>& v, const Criteria&) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  const PdfStats l = pdf_stats(*find(v, "2d-linear"));
  const PdfStats h = pdf_stats(*find(v, "2d-hertz"));
  const PdfStats d = pdf_stats(*find(v, "3d-hertz"));
  Evidence& ev = j.evidence;
  ev.columns = {"system", "ρ", "sd of F/⟨F⟩", "P(F > 2⟨F⟩)"};
  for (const auto& [name, x] : {std::pair{"2d-linear", &l}, std::pair{"2d-hertz", &h}, std::pair{"3d-hertz", &d}})
    ev.rows.push_back({name, fixed(x->rho, 3), pm(x->sd, x->sd_se, 3), pm(x->tail, x->tail_se, 3)});
  if (!std::isfinite(l.sd) || !std::isfinite(h.sd) || !std::isfinite(d.sd)) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a PDF at the largest shown ρ is empty.";
    return j;
  }
  auto tol = [](const PdfStats& a, const PdfStats& b) {
    const double e = combine_se(a.sd_se, b.sd_se);
    return 2 * (std::isfinite(e) ? e : 0);
  };
  const bool nonlinear_wider = h.sd - l.sd > tol(h, l);
  const bool widest_3d = d.sd - h.sd > tol(d, h);
  ev.note = std::string("Nonlinear wider than linear: ") + yes_no(nonlinear_wider) + "; 3D widest: " +
                yes_no(widest_3d) + ".\n";
  j.verdict = nonlinear_wider && widest_3d ? Verdict::holds : Verdict::fails;
  if (j.verdict == Verdict::fails) {
    std::vector<std::string> misses;
    if (!nonlinear_wider)
      misses.push_back("2d-hertz's sd of F/⟨F⟩ (" + fixed(h.sd, 3) + " at ρ = " + fixed(h.rho, 3) +
                       ") is not above 2d-linear's (" + fixed(l.sd, 3) + " at ρ = " + fixed(l.rho, 3) +
                       ") by twice the combined standard error (" + fixed(tol(h, l), 3) + ")");
    if (!widest_3d)
      misses.push_back("3d-hertz's (" + fixed(d.sd, 3) + " at ρ = " + fixed(d.rho, 3) + ") is not above 2d-hertz's (" +
                       fixed(h.sd, 3) + ") by twice the combined standard error (" + fixed(tol(d, h), 3) + ")");
    j.reason = join(misses, "; ") +
               ". Each PDF is taken at its system's largest shown ρ, which the range rule sets (see F_max above).";
  }
  return j;
}

// --- F10 / F11: peaks of the persistence bins at jamming ------------------------------------------

struct Peak {
  bool measurable = false, has = false;
  double value = nan, se = nan, at = nan, later = nan;
  std::size_t later_n = 0;
};

Peak jamming_peak(const System& s, const std::string& column, const Criteria& c) {
  Peak p;
  std::optional<std::size_t> best;
  for (std::size_t r : s.shown)
    if (std::abs(rho(s, r) - s.rho_j) <= c.near + 1e-12) {
      const double x = s.stages.at(r, column);
      if (std::isfinite(x) && (!best || x > s.stages.at(*best, column))) best = r;
    }
  double sum = 0;
  for (std::size_t r : s.shown)
    if (rho(s, r) >= s.rho_j + c.beyond - 1e-12) {
      const double x = s.stages.at(r, column);
      if (std::isfinite(x)) {
        sum += x;
        ++p.later_n;
      }
    }
  if (!best || p.later_n == 0) return p;
  p.measurable = true;
  p.value = s.stages.at(*best, column);
  p.se = se_at(s.stages, *best, column);
  p.at = rho(s, *best);
  p.later = sum / static_cast<double>(p.later_n);
  p.has = p.value > c.peak_ratio * p.later && p.value - p.later > 2 * (std::isfinite(p.se) ? p.se : 0);
  return p;
}

// The measured reason of F11 (p: 2d-linear, 2d-hertz, 3d-hertz): which
// system breaks the pattern, and the linear peak's ratio against the others'.
std::string weak_peak_reason(const Peak p[3], const Criteria& c) {
  auto ratio = [](const Peak& q) { return q.later > 0 ? q.value / q.later : std::numeric_limits<double>::quiet_NaN(); };
  std::ostringstream r;
  const char* names[3] = {"2d-linear", "2d-hertz", "3d-hertz"};
  for (int i = 1; i < 3; ++i)
    if (!p[i].has)
      r << names[i] << " has no weak-bin peak: its value near jamming is " << fixed(ratio(p[i]), 2)
        << " times its mean beyond jamming (a peak needs " << general(c.peak_ratio) << "). ";
  if (p[0].has) {
    r << "2d-linear has a weak-bin peak too, " << fixed(ratio(p[0]), 2) << " times its mean beyond jamming, against "
      << fixed(ratio(p[1]), 2) << " (2d-hertz) and " << fixed(ratio(p[2]), 2) << " (3d-hertz)";
    if (ratio(p[0]) < ratio(p[1]) && ratio(p[0]) < ratio(p[2]))
      r << ": the linear peak is the smallest, so the paper's contrast is there as a matter of degree, but not as "
           "the absence the criterion asks for";
    r << ".";
  }
  return r.str();
}

std::string bin_peak_criterion(const Criteria& c, bool strong) {
  const std::string column = strong ? "strong_N" : "weak_N";
  std::ostringstream cr;
  cr << "Per system (stages.csv `" << column << "`): the largest value over the shown stages within ±" << fixed(c.near, 2)
     << " of ρ_J is a peak when it exceeds " << general(c.peak_ratio)
     << " times the mean over the shown stages with ρ ≥ ρ_J + " << fixed(c.beyond, 2)
     << ", by more than twice its standard error. Holds when "
     << (strong ? "2d-linear has a peak and neither 2d-hertz nor 3d-hertz has one."
                : "2d-hertz and 3d-hertz have a peak and 2d-linear has none.");
  return cr.str();
}

Judgement bin_peak(const std::vector<System>& v, const Criteria& c, bool strong) {
  Judgement j;
  const std::string column = strong ? "strong_N" : "weak_N";
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "ρ at peak", column + " there", "mean for ρ ≥ ρ_J + " + fixed(c.beyond, 2) + " (stages)",
                "ratio", "peak"};
  Peak p[3];
  int i = 0;
  bool measurable = true;
  for (const char* n : {"2d-linear", "2d-hertz", "3d-hertz"}) {
    p[i] = jamming_peak(*find(v, n), column, c);
    if (!p[i].measurable) measurable = false;
    ev.rows.push_back({n, fixed(p[i].at, 3), pm(p[i].value, p[i].se, 4),
                       fixed(p[i].later, 4) + " (" + std::to_string(p[i].later_n) + ")",
                       fixed(p[i].later > 0 ? p[i].value / p[i].later : nan, 2),
                       p[i].measurable ? yes_no(p[i].has) : "—"});
    ++i;
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system has no shown stage near ρ_J or none well beyond it.";
    return j;
  }
  const bool ok = strong ? (p[0].has && !p[1].has && !p[2].has) : (!p[0].has && p[1].has && p[2].has);
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok)
    j.reason = strong ? "the linear system's strong-bin N0/N near jamming is close to its value beyond jamming (the ratio "
                        "column), as in the nonlinear systems, so there is no peak to single it out; the next line "
                        "gives the sizes and the readings of the model measured."
                      : weak_peak_reason(p, c);
  return j;
}

// --- F12: total persistence rises more sharply in 3D ----------------------------------------------

std::string tp_sharper_3d_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "The secant slope of TP_k/N (stages.csv `TP0_N`, `TP1_N`, interpolated linearly in ρ) from ρ_J − "
     << fixed(c.near, 2) << " to ρ_J + " << fixed(c.near, 2)
     << ": for both k = 0 and k = 1 the slope of 3d-hertz exceeds that of each 2D system.";
  return cr.str();
}

Judgement tp_sharper_3d(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "dTP0/N/dρ", "dTP1/N/dρ"};
  double sl[3][2];
  int i = 0;
  bool measurable = true;
  for (const char* n : {"3d-hertz", "2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    for (int k = 0; k < 2; ++k) {
      const std::string col = k == 0 ? "TP0_N" : "TP1_N";
      const double a = interp(s, col, s.rho_j - c.near), b = interp(s, col, s.rho_j + c.near);
      sl[i][k] = (b - a) / (2 * c.near);
      if (!std::isfinite(sl[i][k])) measurable = false;
    }
    ev.rows.push_back({n, fixed(sl[i][0], 2), fixed(sl[i][1], 2)});
    ++i;
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "the shown stages do not cover ρ_J ± " + fixed(c.near, 2) + " in every system.";
    return j;
  }
  bool ok = true;
  for (int k = 0; k < 2; ++k) ok = ok && sl[0][k] > sl[1][k] && sl[0][k] > sl[2][k];
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok) {
    // Which slope misses, against which system, and how wide each jump is
    // (the tanh width of Z_all, transitions.csv rho_J_width): a secant over
    // the same window sees less of a wider rise.
    const char* names[3] = {"3d-hertz", "2d-hertz", "2d-linear"};
    std::vector<std::string> misses;
    for (int k = 0; k < 2; ++k) {
      std::vector<std::string> above;
      for (int q = 1; q < 3; ++q)
        if (!(sl[0][k] > sl[q][k])) above.push_back(std::string(names[q]) + "'s (" + fixed(sl[q][k], 2) + ")");
      if (!above.empty())
        misses.push_back("dTP" + std::to_string(k) + "/N/dρ of 3d-hertz (" + fixed(sl[0][k], 2) + ") is not above " +
                         join(above, " nor "));
    }
    j.reason = join(misses, "; ") + ".";
    double w[3];
    bool widths = true;
    for (int q = 0; q < 3; ++q) {
      w[q] = find(v, names[q])->transitions.at_or_nan(0, "rho_J_width");
      widths = widths && std::isfinite(w[q]);
    }
    if (widths) {
      j.reason += " The tanh width of Z_all (transitions.csv `rho_J_width`) is " + fixed(w[0], 3) + " in 3d-hertz, " +
                  fixed(w[1], 3) + " in 2d-hertz and " + fixed(w[2], 3) + " in 2d-linear";
      j.reason += w[0] > w[1] && w[0] > w[2]
                      ? ": the 3D jump is the widest, so the same window of ±" + fixed(c.near, 2) +
                            " around ρ_J holds less of its rise."
                      : ": the 3D jump is not the widest, so the smaller slope is in the rise itself.";
    }
  }
  return j;
}

// --- F13: rho_p = rho_J --------------------------------------------------------------------------

std::string percolation_at_jamming_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "For every system (stages.csv `percolating_share` at F_th = 0): every shown stage with ρ > ρ_J + "
     << fixed(c.below_gap, 2) << " percolates in at least half the realizations, and no stage with ρ < ρ_J − "
     << fixed(c.below_gap, 2)
     << " does (the stages within ± that margin of ρ_J, half the protocol's step, are left out: ρ_J falls between "
        "stages). transitions.csv `rho_p_first` and `rho_p_stable` are shown beside.";
  return cr.str();
}

Judgement percolation_at_jamming(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  Evidence& ev = j.evidence;
  ev.columns = {"system", "ρ_J", "ρ_p first", "ρ_p stable", "percolating below (ρ)", "not percolating above (ρ)"};
  bool ok = true, measurable = !v.empty();
  std::vector<std::string> early, late;  // measured: where each system breaks the rule, and its Z_all there
  for (const auto& s : v) {
    std::string below, above;
    std::size_t n_below = 0, n_above = 0;
    for (std::size_t r : s.shown) {
      const double x = rho(s, r), share = s.stages.at(r, "percolating_share");
      const bool perc = std::isfinite(share) && share >= 0.5;
      const double z = s.stages.has("Z_all") ? s.stages.at(r, "Z_all") : nan;
      const std::string where = s.name + " at ρ = " + fixed(x, 3) + " (" + fixed(s.rho_j - x, 3) + " " +
                                (x < s.rho_j ? "under" : "over") + " ρ_J = " + fixed(s.rho_j, 3) + ", " +
                                fixed(100 * share, 0) + " % of its realizations percolating" +
                                (std::isfinite(z) ? ", Z_all " + fixed(z, 2) : std::string()) + ")";
      if (x < s.rho_j - c.below_gap) {
        ++n_below;
        if (perc) {
          below += (below.empty() ? "" : ", ") + fixed(x, 3);
          early.push_back(where);
        }
      } else if (x > s.rho_j + c.below_gap) {
        ++n_above;
        if (!perc) {
          above += (above.empty() ? "" : ", ") + fixed(x, 3);
          late.push_back(where);
        }
      }
    }
    if (n_below == 0 || n_above == 0) measurable = false;
    ok = ok && below.empty() && above.empty();
    ev.rows.push_back({s.name, fixed(s.rho_j, 3), fixed(s.transitions.at_or_nan(0, "rho_p_first"), 3),
                       fixed(s.transitions.at_or_nan(0, "rho_p_stable"), 3), below.empty() ? "none" : below,
                       above.empty() ? "none" : above});
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system has no shown stage on one side of ρ_J.";
  } else {
    j.verdict = ok ? Verdict::holds : Verdict::fails;
    if (!ok) {
      if (!early.empty())
        j.reason = "the network spans the box before ρ_J: " + join(early, "; ") +
                   ". A spanning path needs few contacts, so it can form before the contact number jumps.";
      if (!late.empty())
        j.reason += std::string(early.empty() ? "" : " ") + "No spanning cluster past ρ_J: " + join(late, "; ") + ".";
    }
  }
  return j;
}

// --- F14: <S>/N largest at a higher threshold in 3D ------------------------------------------------

std::string cluster_size_threshold_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "F* = the F_th of the largest ⟨S⟩/N (thresholds.csv `S_N`) over the shown stages with ρ > ρ_J + "
     << fixed(c.below_gap, 2) << ". Holds when F*(3d-hertz) > F*(2d-hertz) and F*(3d-hertz) > F*(2d-linear).";
  return cr.str();
}

Judgement cluster_size_threshold(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  const auto missing = missing_systems(v, {"2d-hertz", "2d-linear", "3d-hertz"});
  if (!missing.empty()) return missing_tables(missing);
  Evidence& ev = j.evidence;
  ev.columns = {"system", "F* (ours)", "ρ there", "⟨S⟩/N there", "F* (paper)"};
  double fs[3];
  int i = 0;
  for (const char* n : {"3d-hertz", "2d-hertz", "2d-linear"}) {
    const System& s = *find(v, n);
    double best = -1, bf = nan, br = nan;
    for (std::size_t r : s.shown) {
      if (rho(s, r) <= s.rho_j + c.below_gap) continue;
      for (std::size_t k = 0; k < s.f_th.size(); ++k) {
        auto t = trow(s, r, k);
        if (!t) continue;
        const double x = s.thresholds.at(*t, "S_N");
        if (std::isfinite(x) && x > best) {
          best = x;
          bf = s.f_th[k];
          br = rho(s, r);
        }
      }
    }
    fs[i] = bf;
    const char* paper = i == 0 ? "≈ 2.0" : i == 1 ? "1.5" : "1.25";
    ev.rows.push_back({n, fixed(bf, 2), fixed(br, 3), fixed(best >= 0 ? best : nan, 4), paper});
    ++i;
  }
  if (!std::isfinite(fs[0]) || !std::isfinite(fs[1]) || !std::isfinite(fs[2])) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system has no shown stage beyond jamming.";
    return j;
  }
  const bool ok = fs[0] > fs[1] && fs[0] > fs[2];
  j.verdict = ok ? Verdict::holds : Verdict::fails;
  if (!ok) {
    std::vector<std::string> not_above;
    if (!(fs[0] > fs[1])) not_above.push_back("2d-hertz's " + fixed(fs[1], 2));
    if (!(fs[0] > fs[2])) not_above.push_back("2d-linear's " + fixed(fs[2], 2));
    j.reason = "the largest ⟨S⟩/N of 3d-hertz beyond jamming lies at F_th = " + fixed(fs[0], 2) + ", not above " +
               join(not_above, " and ") + " (the table above: the threshold and ρ of each maximum).";
  }
  return j;
}

// --- F15: S_p ~ 1 at F_th > 2 beyond jamming ----------------------------------------------------------

std::string sp_large_threshold_criterion(const Criteria& c) {
  std::ostringstream cr;
  cr << "Over the shown stages with ρ > ρ_J + " << fixed(c.below_gap, 2)
     << " and F_th > 2 where S_p ≠ 0: the mean lies within 1 ± " << fixed(c.sp_mean_band, 2) << " and at least "
     << fixed(100 * c.majority, 0) << " % of the values within 1 ± " << fixed(c.sp_band, 2) << ", in every system.";
  return cr.str();
}

Judgement sp_large_threshold(const std::vector<System>& v, const Criteria& c) {
  Judgement j;
  Evidence& ev = j.evidence;
  ev.columns = {"system", "values", "mean S_p", "min", "max", "share within 1 ± " + fixed(c.sp_band, 2),
                "mean cluster size ⟨s⟩ (particles)", "S_p of open paths of that size, 1 − 1/⟨s⟩"};
  bool ok = true, measurable = !v.empty(), any_short = false, any_complex = false;
  std::vector<std::pair<std::string, SpNearOne>> sps;
  for (const auto& s : v) {
    const auto beyond = shown_where(s, [&](double r) { return r > s.rho_j + c.below_gap; });
    const SpNearOne sp = sp_near_one(s, s.name, beyond, [](double f) { return f > 2 + 1e-9; }, c, ev);
    sps.emplace_back(s.name, sp);
    if (!sp.measurable) {
      measurable = false;
      continue;
    }
    ok = ok && sp.fine;
    any_short = any_short || sp.short_paths;
    any_complex = any_complex || sp.complex_clusters;
  }
  if (!measurable) {
    j.verdict = Verdict::unmeasurable;
    j.reason = "a system has no cluster above 2⟨F⟩ in half its realizations beyond jamming.";
  } else {
    j.verdict = ok ? Verdict::holds : Verdict::fails;
    if (any_complex) j.reason = "the clusters above 2⟨F⟩ are more complex than open paths in some system (mean S_p ≥ 1). ";
    if (any_short)
      j.reason += "S_p in [0.5, 1) is still the range of open paths, as the paper concludes; values near 0.5 mean short "
                 "paths of two or three particles above 2⟨F⟩ rather than long chains — what \"S_p ≈ 1\" suggests.";
    if (!ok) j.reason += tree_reason(sps, c);
  }
  return j;
}

// The fifteen findings, in the order of the report.
const FindingRule kRules[] = {
    {"F1",
     "B1/N = 0 below jamming, rising after",
     "Sec. V A, Fig. 7: \"for small ρ below jamming we do not observe any loops forming and only beyond "
     "jamming, B1/N starts to rise and then plateaus\" — for all three systems.",
     b1_below_jamming_criterion,
     b1_below_jamming},
    {"F2",
     "B1/N larger in 3D",
     "Sec. V A, Fig. 7: \"The only visible difference between 2D and 3D systems is the larger magnitude of "
     "B1/N for the 3D case.\"",
     b1_larger_3d_criterion,
     b1_larger_3d},
    {"F3",
     "B0/N ridge near ρ_J for the nonlinear systems, not for the linear one",
     "Sec. V A, Fig. 6: \"for small values of F_th < 0.5, the systems based on the non-linear force model develop "
     "a pronounced peak near the respective jamming packing fractions\"; \"for the linear force model the peak in "
     "B0/N is rather insignificant\".",
     b0_ridge_criterion,
     b0_ridge},
    {"F4",
     "S_p ≈ 1 below jamming (2D)",
     "Sec. V B, Figs. 8-9: \"we focus first on the 2D systems, and small packing fractions, ρ < ρ_J. We observe "
     "that for both systems S_p ≈ 1.\"",
     sp_below_criterion,
     sp_below},
    {"F5",
     "S_p larger for linear than nonlinear below jamming, small F_th (2D)",
     "Sec. V B: below jamming \"S_p is consistently larger for the linear system compared to the "
     "non-linear one, in particular for smaller values of F_th\".",
     [](const Criteria& c) { return sp_linear_vs_nonlinear_criterion(c, false); },
     [](const std::vector<System>& v, const Criteria& c) { return sp_linear_vs_nonlinear(v, c, false); }},
    {"F6",
     "S_p larger for linear than nonlinear near average thresholds, beyond jamming (2D)",
     "Sec. V B: \"for ρ > ρ_J ... The differences between linear and non-linear systems appear when "
     "smaller values of F_th are considered: here we find that the values of S_p are significantly larger "
     "for the linear compared to the non-linear system\"; \"for a significant range of force thresholds "
     "around the average force, the clusters are significantly more complex\" for linear.",
     [](const Criteria& c) { return sp_linear_vs_nonlinear_criterion(c, true); },
     [](const std::vector<System>& v, const Criteria& c) { return sp_linear_vs_nonlinear(v, c, true); }},
    {"F7",
     "3D percolating cluster small near ρ_J (2D: almost all particles)",
     "Sec. IV C, Fig. 5: at F_th ≈ 0 \"the percolating cluster in the 2D systems contains almost all the "
     "particles. However, in the 3D case, in particular for ρ ≈ ρ_J, the percolating cluster contains only a very "
     "small number of particles\".",
     percolating_small_near_jamming_criterion,
     percolating_small_near_jamming},
    {"F8",
     "3D percolating cluster small at F_th > 2",
     "Sec. IV C: \"In 3D, on the other hand, we can find a percolating cluster composed of a very small "
     "percentage of particles, particularly when F_th > 2.0\"; in 2D \"whenever percolating cluster exists ... it "
     "is composed of a significant number of particles\".",
     percolating_small_large_threshold_criterion,
     percolating_small_large_threshold},
    {"F9",
     "Force PDFs wider for nonlinear, widest in 3D",
     "Sec. IV A, Fig. 3: at ρ ≈ ρ_max \"smaller width of PDF(F) in the linear system ... The systems based on the "
     "non-linear force model have wider distribution and in the 3D system we observe the largest variation.\"",
     pdf_width_criterion,
     pdf_width},
    {"F10",
     "Strong-bin peak at jamming for the linear system only",
     "Sec. V C, Fig. 11(g-h): \"the 2D system based on the linear force model develops a peak of N0/N "
     "during jamming, while for the non-linear systems such a peak is lacking, since these systems show "
     "large values of N0/N beyond jamming as well.\"",
     [](const Criteria& c) { return bin_peak_criterion(c, true); },
     [](const std::vector<System>& v, const Criteria& c) { return bin_peak(v, c, true); }},
    {"F11",
     "Weak-bin peak at jamming for the nonlinear systems only",
     "Sec. V C, Fig. 11(c-d): \"a pronounced peak in the weak force bin around jamming for the systems "
     "based on the non-linear interaction model, but not for the linear one.\"",
     [](const Criteria& c) { return bin_peak_criterion(c, false); },
     [](const std::vector<System>& v, const Criteria& c) { return bin_peak(v, c, false); }},
    {"F12",
     "TP0 and TP1 rise more sharply near ρ_J in 3D",
     "Sec. V C, Fig. 12: \"a significantly more prominent increase of these measures close to ρ_J for the 3D "
     "system, compared to the 2D ones.\"",
     tp_sharper_3d_criterion,
     tp_sharper_3d},
    {"F13",
     "Percolation at jamming, ρ_p = ρ_J",
     "Sec. IV: \"We indeed observe the formation of a stable percolating cluster ... for any (and only when) ρ > "
     "ρ_J, confirming that ρ_p = ρ_J.\"",
     percolation_at_jamming_criterion,
     percolation_at_jamming},
    {"F14",
     "⟨S⟩/N beyond jamming largest at a higher F_th in 3D",
     "Sec. IV B, Fig. 4: in 2D the largest ⟨S⟩/N are observed for F_th = 1.25 (linear, paper) and 1.5 (non-linear, "
     "paper); \"In the 3D system, the largest values of ⟨S⟩/N are observed for F_th ≈ 2.0\" (paper).",
     cluster_size_threshold_criterion,
     cluster_size_threshold},
    {"F15",
     "S_p ≈ 1 at F_th > 2 beyond jamming (open paths), all systems",
     "Sec. V B: \"For large force thresholds (considering forces larger than twice the average force), the force "
     "networks are typically composed of open paths for all systems considered\"; 3D: \"For F_th > 2.0, we find "
     "S_p ≈ 1.0\".",
     sp_large_threshold_criterion,
     sp_large_threshold},
};

}  // namespace

std::string Evidence::markdown() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string out;
    for (const auto& cell : cells) out += "| " + cell + (cell.empty() ? "" : " ");
    return out + "|\n";
  };
  std::string out;
  if (!columns.empty()) {
    out += line(columns);
    out += "|";
    for (std::size_t k = 0; k < columns.size(); ++k) out += "---|";
    out += "\n";
    for (const auto& row : rows) out += line(row);
    if (!note.empty()) out += "\n";
  }
  return out + note;
}

std::span<const FindingRule> finding_rules() { return kRules; }

std::vector<Finding> evaluate_findings_with(std::vector<System> systems, System replacement, const Criteria& c) {
  auto it = std::find_if(systems.begin(), systems.end(), [&](const System& s) { return s.name == replacement.name; });
  if (it == systems.end()) return {};
  *it = std::move(replacement);
  return evaluate_findings(systems, c);
}

std::vector<Finding> evaluate_findings(const std::vector<System>& systems, const Criteria& c) {
  std::vector<Finding> out;
  for (const FindingRule& rule : finding_rules()) {
    Judgement j = rule.judge(systems, c);
    out.push_back({rule.id, rule.title, rule.paper, rule.criterion(c), j.evidence.markdown(), j.verdict,
                   std::move(j.reason)});
  }
  return out;
}

// --- B2: flag complex against 2-skeleton --------------------------------------------------------------

namespace {

struct Growth {
  bool measurable = false, vanishes = false, monotone = false, grows = false;
  double below_max = nan, first = nan, last = nan;
  std::size_t below_n = 0, beyond_n = 0, drops = 0;
};

Growth growth_of(const System& s, const std::string& column, const Criteria& c) {
  Growth g;
  if (!s.stages.has(column)) return g;
  double bm = 0;
  for (std::size_t r : s.shown) {
    if (rho(s, r) >= s.rho_j - c.below_gap) continue;
    const double x = s.stages.at(r, column);
    if (!std::isfinite(x)) continue;
    bm = std::max(bm, x);
    ++g.below_n;
  }
  std::vector<std::size_t> beyond;
  for (std::size_t r : s.shown)
    if (rho(s, r) > s.rho_j + c.below_gap && std::isfinite(s.stages.at(r, column))) beyond.push_back(r);
  g.beyond_n = beyond.size();
  if (g.below_n == 0 || beyond.size() < 2) return g;
  g.measurable = true;
  g.below_max = bm;
  g.vanishes = bm < c.b2_zero;
  g.first = s.stages.at(beyond.front(), column);
  g.last = s.stages.at(beyond.back(), column);
  for (std::size_t k = 0; k + 1 < beyond.size(); ++k) {
    const double a = s.stages.at(beyond[k], column), b = s.stages.at(beyond[k + 1], column);
    double tol = 2 * combine_se(se_at(s.stages, beyond[k], column), se_at(s.stages, beyond[k + 1], column));
    if (!std::isfinite(tol)) tol = 0.05 * std::abs(g.last);  // no standard error in the table: 5 % of the final value
    if (b < a - tol) ++g.drops;
  }
  g.monotone = g.drops == 0;
  g.grows = g.last > g.first && g.last >= std::max(c.b2_zero, 10 * bm);
  return g;
}

std::string growth_row(const std::string& label, const Growth& g) {
  std::ostringstream o;
  o << "| " << label << " | " << g.below_n << " | " << general(g.below_max) << " | " << g.beyond_n << " | "
    << general(g.first) << " → " << general(g.last) << " | " << g.drops << " | " << yes_no(g.vanishes) << " | "
    << yes_no(g.monotone && g.grows) << " | "
    << (g.measurable ? (g.vanishes && g.monotone && g.grows ? "matches" : "does not match") : "not measurable")
    << " |\n";
  return o.str();
}

Verdict verdict_of(const Growth& g) {
  if (!g.measurable) return Verdict::unmeasurable;
  return g.vanishes && g.monotone && g.grows ? Verdict::holds : Verdict::fails;
}

}  // namespace

B2Summary evaluate_b2(const std::vector<System>& systems, const Criteria& c) {
  B2Summary out;
  const System* s = find(systems, "3d-hertz");
  if (!s || !s->stages.has("B2_N")) return out;
  out.present = true;
  const bool skel = s->stages.has("B2_skel_N");
  std::ostringstream t;
  t << "| stage | ρ | B2/N flag | B2/N 2-skeleton | TP2/N flag | TP2/N 2-skeleton |\n|---|---|---|---|---|---|\n";
  for (std::size_t r : s->shown) {
    t << "| " << stage_of(*s, r) << " | " << fixed(rho(*s, r), 3) << " | "
      << pm(s->stages.at(r, "B2_N"), se_at(s->stages, r, "B2_N"), 4) << " | "
      << (skel ? pm(s->stages.at(r, "B2_skel_N"), se_at(s->stages, r, "B2_skel_N"), 4) : std::string("—")) << " | "
      << general(s->stages.at_or_nan(r, "TP2_N")) << " | " << general(s->stages.at_or_nan(r, "TP2_skel_N")) << " |\n";
  }
  out.table = t.str();
  const Growth fb = growth_of(*s, "B2_N", c), sb = growth_of(*s, "B2_skel_N", c);
  const Growth ft = growth_of(*s, "TP2_N", c), st = growth_of(*s, "TP2_skel_N", c);
  std::ostringstream e;
  e << "| measure | stages below | max below | stages beyond | first → last beyond | drops | vanishes below | grows "
       "monotonously | the paper's statement |\n|---|---|---|---|---|---|---|---|---|\n";
  e << growth_row("B2/N, flag complex", fb) << growth_row("B2/N, 2-skeleton", sb) << growth_row("TP2/N, flag complex", ft)
    << growth_row("TP2/N, 2-skeleton", st);
  out.evidence = e.str();
  out.flag = verdict_of(fb);
  out.skeleton = verdict_of(sb);
  out.flag_tp = verdict_of(ft);
  out.skeleton_tp = verdict_of(st);
  return out;
}

}  // namespace forcenet::report
