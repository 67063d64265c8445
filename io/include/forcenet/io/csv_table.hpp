// Reading and writing the small numeric CSV tables forcenet produces (the
// per-stage table of compress-demo, the ensemble tables of docs/ensembles.md):
// a header line of column names, then rows of comma-separated fields. A field
// may be empty (a value that is not defined, e.g. a standard error over one
// realization). No quoting: names and values never contain commas.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace forcenet::io {

class CsvTable {
public:
  CsvTable() = default;
  explicit CsvTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  std::size_t row_count() const noexcept { return rows_.size(); }
  // Where the table was read from ("" if built in memory), for messages.
  const std::string& source() const noexcept { return source_; }

  bool has_column(const std::string& name) const noexcept;
  // Throws InputError "FILE: no column 'name'" when it is missing.
  std::size_t column(const std::string& name) const;

  const std::string& text(std::size_t row, std::size_t column) const;
  const std::string& text(std::size_t row, const std::string& name) const { return text(row, column(name)); }
  // The field as a number; nullopt when it is empty. Throws ParseError naming
  // the file, line and column when it is not a number.
  std::optional<double> number(std::size_t row, std::size_t column) const;
  std::optional<double> number(std::size_t row, const std::string& name) const { return number(row, column(name)); }
  // Like number(), but an empty field is an error too.
  double required(std::size_t row, const std::string& name) const;
  // Every row's value of a column (empty fields as NaN).
  std::vector<double> numbers(const std::string& name) const;

  // Appends a row; throws forcenet::Error when its size differs from the header's.
  void add_row(std::vector<std::string> fields);

  // Header then rows, '\n' line ends.
  void write(std::ostream& out) const;

private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> lines_;  // line number of each row in its file (0 if built in memory)
  std::string source_;
  friend CsvTable read_csv_table(const std::filesystem::path& path);
};

// Reads a table. Lines that are empty or start with '#' are skipped. Throws
// ParseError ("FILE:LINE: problem") for a missing file, an empty file, a
// repeated column name, or a row with the wrong number of fields.
CsvTable read_csv_table(const std::filesystem::path& path);

// A number as tables print it: %.10g, "" for NaN, "inf"/"-inf" for infinities.
std::string csv_number(double value);
std::string csv_number(std::optional<double> value);

}  // namespace forcenet::io
