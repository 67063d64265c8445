#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/csv_table.hpp"

namespace fs = std::filesystem;
namespace fio = forcenet::io;

namespace {

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("forcenet-csv-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(CsvTable, ReadsNumbersAndEmptyFields) {
  const auto p = write_temp("ok.csv", "# comment\nstage,rho,se\n1,0.5,\n2, 0.52 ,1e-3\r\n\n");
  const auto t = fio::read_csv_table(p);
  ASSERT_EQ(t.row_count(), 2u);
  EXPECT_EQ(t.columns().size(), 3u);
  EXPECT_DOUBLE_EQ(t.required(1, "rho"), 0.52);
  EXPECT_FALSE(t.number(0, "se").has_value());
  EXPECT_TRUE(std::isnan(t.numbers("se")[0]));
  EXPECT_DOUBLE_EQ(t.numbers("se")[1], 1e-3);
  EXPECT_THROW(t.column("missing"), forcenet::InputError);
  fs::remove(p);
}

TEST(CsvTable, ErrorsNameFileLineAndProblem) {
  const auto p = write_temp("bad.csv", "a,b\n1,2\n3\n");
  try {
    fio::read_csv_table(p);
    FAIL();
  } catch (const forcenet::ParseError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.problem(), "1 fields, the header has 2");
  }
  const auto q = write_temp("nan.csv", "a,b\n1,x\n");
  const auto t = fio::read_csv_table(q);
  try {
    (void)t.number(0, "b");
    FAIL();
  } catch (const forcenet::ParseError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("column 'b'"), std::string::npos);
  }
  EXPECT_THROW(t.required(0, "b"), forcenet::ParseError);
  EXPECT_THROW(fio::read_csv_table(write_temp("dup.csv", "a,a\n")), forcenet::ParseError);
  EXPECT_THROW(fio::read_csv_table(write_temp("empty.csv", "")), forcenet::ParseError);
  EXPECT_THROW(fio::read_csv_table("/nonexistent/forcenet.csv"), forcenet::ParseError);
  fs::remove(p);
  fs::remove(q);
}

TEST(CsvTable, WritesWhatItReads) {
  fio::CsvTable t({"x", "y"});
  t.add_row({fio::csv_number(0.1), fio::csv_number(std::nan(""))});
  t.add_row({fio::csv_number(1.0 / 0.0), fio::csv_number(std::optional<double>{})});
  EXPECT_THROW(t.add_row({"1"}), forcenet::Error);
  std::ostringstream s;
  t.write(s);
  EXPECT_EQ(s.str(), "x,y\n0.1,\ninf,\n");
}

}  // namespace
