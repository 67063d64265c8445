// The line of each record of a file, for the readers' messages about a
// record found after the whole file is read (a repeated contact:
// ContactNetwork::first_repeated_contact).
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace forcenet::io::detail {

// The line of each record, from the few places where records are not on
// consecutive lines (comments, blank lines, other records in between): a
// plain list of lines would take a fresh array as long as the contacts.
class RecordLines {
public:
  void add(std::size_t record, std::size_t line) {
    if (anchors_.empty() || anchors_.back().second + (record - anchors_.back().first) != line)
      anchors_.emplace_back(record, line);
  }
  std::size_t line(std::size_t record) const {
    auto it = std::upper_bound(anchors_.begin(), anchors_.end(), record,
                               [](std::size_t r, const std::pair<std::size_t, std::size_t>& a) { return r < a.first; });
    --it;  // the anchor at or before `record` (records start at anchor 0)
    return it->second + (record - it->first);
  }

private:
  std::vector<std::pair<std::size_t, std::size_t>> anchors_;  // (record, line)
};

}  // namespace forcenet::io::detail
