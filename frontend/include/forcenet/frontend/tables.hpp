// The column schemas of the tables the front-ends write: pd-tool stats and
// forcenet.stats, pd-tool pdf and forcenet.pdf, pd-tool series. One list of
// columns each: a CSV writer and the Python package's column dict both walk it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "forcenet/topology/snapshot.hpp"

namespace forcenet::frontend {

// One cell: a count, a number that may be undefined (a mean over nothing, a
// ratio without denominator: an empty CSV field, NaN in Python), or a text.
using Cell = std::variant<std::size_t, std::optional<double>, std::string>;
enum class CellKind { Count, Number, Text };

template <class Row>
struct Column {
  const char* name;
  CellKind kind;
  std::function<Cell(const Row&)> get;
};

// A text as a CSV field: quoted (quotes doubled) only when it holds a comma, quote or line break.
std::string csv_quoted(const std::string& text);

// As a CSV field: a count in decimal, a number by format_number or empty, a text as it is.
std::string csv_field(const Cell& cell);

// The header line and one line per row, comma separated.
template <class Row>
void write_csv(std::ostream& out, const std::vector<Column<Row>>& columns, const std::vector<Row>& rows) {
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c].name;
  out << '\n';
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << csv_field(columns[c].get(row));
    out << '\n';
  }
}

// pd-tool stats / forcenet.stats: one row per threshold (docs/statistics.md).
struct StatsRow {
  const topology::ClusterSummary& clusters;
  const topology::ContactNumber& z;  // of the whole network, the same in every row
};
const std::vector<Column<StatsRow>>& stats_columns();
std::vector<StatsRow> stats_rows(const std::vector<topology::ClusterSummary>& clusters,
                                 const topology::ContactNumber& z);

// pd-tool pdf / forcenet.pdf: one row per bin.
struct PdfRow {
  const topology::Histogram& histogram;
  std::size_t bin;
};
const std::vector<Column<PdfRow>>& pdf_columns();
std::vector<PdfRow> pdf_rows(const topology::Histogram& histogram);

// pd-tool series: the header for H0..H_top and the extra thresholds, and one
// row (line end included) of snapshot `index` with its persistence result.
std::string series_header(int top, const std::vector<double>& thresholds);
std::string series_row(std::size_t index, const topology::Snapshot& snapshot, const topology::PersistenceResult& result,
                       const std::vector<double>& thresholds);

}  // namespace forcenet::frontend
