#include "forcenet/topology/measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "forcenet/error.hpp"

namespace forcenet::topology {

namespace {
void check_threshold(Force t) {
  if (std::isnan(t) || t < 0)
    throw InputError("force thresholds must be non-negative numbers, got " + std::to_string(t));
}
}  // namespace

std::vector<std::size_t> betti_numbers(const Diagram& diagram, std::span<const Force> thresholds) {
  // Every point has d < b, so #{d <= t < b} = #{b > t} - #{d > t}. Essential
  // classes have d = 0 and, for t >= 0, only enter the first count.
  std::vector<Force> births, deaths;
  births.reserve(diagram.size());
  deaths.reserve(diagram.pairs.size());
  for (const auto& p : diagram.pairs) {
    births.push_back(p.birth);
    deaths.push_back(p.death);
  }
  births.insert(births.end(), diagram.essential.begin(), diagram.essential.end());
  std::sort(births.begin(), births.end());
  std::sort(deaths.begin(), deaths.end());

  std::vector<std::size_t> betti;
  betti.reserve(thresholds.size());
  for (Force t : thresholds) {
    check_threshold(t);
    const auto born = births.end() - std::upper_bound(births.begin(), births.end(), t);
    const auto dead = deaths.end() - std::upper_bound(deaths.begin(), deaths.end(), t);
    betti.push_back(static_cast<std::size_t>(born - dead));
  }
  return betti;
}

std::size_t betti_number(const Diagram& diagram, Force threshold) {
  return betti_numbers(diagram, std::span<const Force>(&threshold, 1)).front();
}

std::vector<Force> threshold_grid(Force start, Force stop, Force step) {
  if (!std::isfinite(start) || !std::isfinite(stop) || !std::isfinite(step))
    throw InputError("threshold grid start, stop and step must be finite");
  if (!(step > 0)) throw InputError("threshold grid step must be positive");
  if (stop < start) throw InputError("threshold grid stop is below its start");
  const double count = std::floor((stop - start) / step + 1e-9);
  if (count > 1e7) throw InputError("threshold grid has more than 10^7 points");
  std::vector<Force> grid;
  const auto n = static_cast<std::size_t>(count);
  grid.reserve(n + 1);
  // start + k * step (no drift from repeated addition), rounded to 12
  // significant digits so that 0:3:0.05 holds 0.15 and not 0.15000000000000002:
  // the threshold used is then the one printed.
  for (std::size_t k = 0; k <= n; ++k) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", start + static_cast<Force>(k) * step);
    grid.push_back(std::strtod(text, nullptr));
  }
  return grid;
}

Force total_persistence(const Diagram& diagram) {
  Force sum = 0;
  for (const auto& p : diagram.pairs) sum += p.birth - p.death;
  for (Force b : diagram.essential) sum += b;
  return sum;
}

PersistenceBins persistence_bins(const Diagram& diagram, const BinEdges& edges) {
  PersistenceBins bins;
  auto classify = [&](Force birth, Force death) {
    if (birth - death <= edges.rough_max_lifespan)
      ++bins.rough;
    else if (birth < edges.medium_min_birth)
      ++bins.weak;
    else if (birth < edges.strong_min_birth)
      ++bins.medium;
    else
      ++bins.strong;
  };
  for (const auto& p : diagram.pairs) classify(p.birth, p.death);
  for (Force b : diagram.essential) classify(b, 0);
  return bins;
}

}  // namespace forcenet::topology
