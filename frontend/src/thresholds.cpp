#include "forcenet/frontend/thresholds.hpp"

#include <charconv>
#include <cmath>

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"

namespace forcenet::frontend {

ThresholdRules ensemble_threshold_rules() {
  ThresholdRules r;
  r.increasing = true;
  r.max_count = 10000;
  return r;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  return std::string(buffer, end);
}

void check_thresholds(const std::vector<double>& values, const std::string& option, const ThresholdRules& rules) {
  for (double t : values)
    if (!(t >= 0)) throw InputError(option + ": thresholds must be non-negative, got " + format_number(t));
  for (double t : values)
    if (!std::isfinite(t)) throw InputError(option + ": thresholds must be finite, got " + format_number(t));
  if (rules.increasing)
    for (std::size_t k = 1; k < values.size(); ++k)
      if (!(values[k] > values[k - 1]))
        throw InputError(option + ": thresholds must increase, got " + format_number(values[k]) + " after " +
                         format_number(values[k - 1]));
  if (rules.max_count != 0 && values.size() > rules.max_count)
    throw InputError(option + ": more than " + std::to_string(rules.max_count) + " thresholds");
}

std::vector<double> parse_thresholds(std::string_view spec, const std::string& option, const ThresholdRules& rules) {
  const bool grid = spec.find(':') != std::string_view::npos;
  const char sep = grid ? ':' : ',';
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto end = spec.find(sep, start);
    const std::string_view part = spec.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    double value = 0;
    auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size())
      throw InputError(option + ": '" + std::string(part) + "' is not a number (LO:HI:STEP or T1,T2,...)");
    values.push_back(value);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (grid) {
    if (values.size() != 3) throw InputError(option + ": a grid is LO:HI:STEP, got '" + std::string(spec) + "'");
    try {
      values = topology::threshold_grid(values[0], values[1], values[2]);
    } catch (const InputError& e) {
      throw InputError(option + " " + std::string(spec) + ": " + e.what());
    }
  }
  check_thresholds(values, option, rules);
  return values;
}

}  // namespace forcenet::frontend
