// Force-threshold specs, read the same way by pd-tool (-t/--thresholds),
// compress-demo (--thresholds) and the Python package (thresholds=...).
//
// The grammar, the one text the docs quote:
//
//   SPEC  = GRID | LIST
//   GRID  = LO ":" HI ":" STEP      the inclusive grid LO, LO+STEP, ..., up to HI
//                                   (forcenet::topology::threshold_grid: finite,
//                                   STEP > 0, HI >= LO, at most 10^7 points)
//   LIST  = T ("," T)*              the thresholds in the order given
//   LO, HI, STEP, T = a decimal number as C++'s std::from_chars reads it
//                     (no sign "+", no spaces, no hex; e.g. 0.5, 2, 1e-3)
//
// The rules every front-end applies: every threshold is finite and >= 0.
// A front-end may add two rules of its own, said by ThresholdRules: the list
// must be strictly increasing (compress-demo's ensemble tables, one row per
// threshold and stage) and a cap on the count (compress-demo: 10000).
//
// Every message is "OPTION: ..." or, for a grid the library refuses,
// "OPTION SPEC: ...", where OPTION is the name the front-end gives (the
// option as typed on the command line, or the Python keyword): the text after
// it is the same in all three front-ends.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace forcenet::frontend {

struct ThresholdRules {
  bool increasing = false;    // a list must be strictly increasing
  std::size_t max_count = 0;  // 0: no cap beyond the grid's own 10^7
};

// compress-demo's ensemble analysis: increasing, at most 10000 thresholds.
ThresholdRules ensemble_threshold_rules();

// Reads SPEC by the grammar above; throws forcenet::InputError naming `option`.
std::vector<double> parse_thresholds(std::string_view spec, const std::string& option,
                                     const ThresholdRules& rules = {});

// The rules alone, for thresholds given as numbers (a Python array).
void check_thresholds(const std::vector<double>& thresholds, const std::string& option,
                      const ThresholdRules& rules = {});

// The shortest text that reads back as the same double ("nan" for NaN).
std::string format_number(double value);

}  // namespace forcenet::frontend
