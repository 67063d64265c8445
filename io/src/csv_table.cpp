#include "forcenet/io/csv_table.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

#include "forcenet/error.hpp"
#include "forcenet/io/input_file.hpp"
#include "text_fields.hpp"

namespace forcenet::io {

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // Trim spaces around a field.
    const auto a = field.find_first_not_of(" \t");
    const auto b = field.find_last_not_of(" \t");
    fields.push_back(a == std::string::npos ? std::string() : field.substr(a, b - a + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

bool CsvTable::has_column(const std::string& name) const noexcept {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns_.size(); ++k)
    if (columns_[k] == name) return k;
  throw InputError((source_.empty() ? std::string("table") : source_) + ": no column '" + name + "'");
}

const std::string& CsvTable::text(std::size_t row, std::size_t col) const {
  if (row >= rows_.size() || col >= columns_.size())
    throw Error("CsvTable: row " + std::to_string(row) + ", column " + std::to_string(col) + " out of range");
  return rows_[row][col];
}

std::optional<double> CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& t = text(row, col);
  if (t.empty()) return std::nullopt;
  if (auto v = detail::parse_double(t)) return *v;
  throw ParseError(source_.empty() ? "table" : source_, lines_[row],
                   "column '" + columns_[col] + "': " + detail::quote(t) + " is not a number");
}

double CsvTable::required(std::size_t row, const std::string& name) const {
  const std::size_t col = column(name);
  if (auto v = number(row, col)) return *v;
  throw ParseError(source_.empty() ? "table" : source_, lines_[row], "column '" + name + "' is empty");
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const std::size_t col = column(name);
  std::vector<double> out;
  out.reserve(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r)
    out.push_back(number(r, col).value_or(std::numeric_limits<double>::quiet_NaN()));
  return out;
}

void CsvTable::add_row(std::vector<std::string> fields) {
  if (fields.size() != columns_.size())
    throw Error("CsvTable: a row of " + std::to_string(fields.size()) + " fields under a header of " +
                std::to_string(columns_.size()));
  rows_.push_back(std::move(fields));
  lines_.push_back(0);
}

void CsvTable::write(std::ostream& out) const {
  for (std::size_t k = 0; k < columns_.size(); ++k) out << (k ? "," : "") << columns_[k];
  out << '\n';
  for (const auto& row : rows_) {
    for (std::size_t k = 0; k < row.size(); ++k) out << (k ? "," : "") << row[k];
    out << '\n';
  }
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  const std::string name = input_name(path);
  const auto stream = open_input_file(path);
  std::istream& in = *stream;
  CsvTable table;
  table.source_ = name;
  std::string line;
  std::size_t number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    auto fields = split_commas(line);
    if (!header) {
      std::set<std::string> seen;
      for (const auto& f : fields) {
        if (f.empty()) throw ParseError(name, number, "empty column name in the header");
        if (!seen.insert(f).second) throw ParseError(name, number, "column '" + f + "' appears twice");
      }
      table.columns_ = std::move(fields);
      header = true;
      continue;
    }
    if (fields.size() != table.columns_.size())
      throw ParseError(name, number,
                       std::to_string(fields.size()) + " fields, the header has " + std::to_string(table.columns_.size()));
    table.rows_.push_back(std::move(fields));
    table.lines_.push_back(number);
  }
  if (in.bad()) throw ParseError(name, number, "read error");
  if (!header) throw ParseError(name, 0, "empty table (no header line)");
  return table;
}

std::string csv_number(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

std::string csv_number(std::optional<double> value) { return value ? csv_number(*value) : std::string(); }

}  // namespace forcenet::io
