#include "smclab/core/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "smclab/core/error.hpp"
#include "test_files.hpp"

namespace smclab::core {
namespace {

using smclab::testing::WriteTemp;

TEST(Csv, ReadsHeaderCommentsAndRows) {
  const auto p = WriteTemp("smclab_csv1.csv", "# c\nt,m1,m2\n0,1,2\n\n1.5, 3 ,4\n");
  const NumericTable t = ReadNumericCsv(p, {"t", "m1", "m2"});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<double>{1.5, 3, 4}));
}

TEST(Csv, FaultsNameFileAndLine) {
  auto expect_msg = [](const std::string& text, const std::string& piece) {
    const auto p = WriteTemp("smclab_csv2.csv", text);
    try {
      ReadNumericCsv(p, {"t", "m1", "m2"});
      FAIL() << "no throw for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
    }
  };
  expect_msg("t,m1\n0,1\n", "header must be 't,m1,m2'");
  expect_msg("t,m1,m2\n0,1\n", "line 2: expected 3 values, got 2");
  expect_msg("t,m1,m2\n0,1,x\n", "line 2: 'x' is not a finite number");
  expect_msg("t,m1,m2\n0,1,nan\n", "'nan' is not a finite number");
  expect_msg("", "empty");
  expect_msg(std::string("t,m1,m2\n0,1,\0\x01", 13), "binary data (a NUL byte)");
  EXPECT_THROW(ReadNumericCsv("/nonexistent/x.csv", {"t"}), InputError);
}

// Every table smclab writes goes through CsvTable: numbers to ten digits, a missing value an
// empty cell, exact values in shortest round-trip form — and a row with another number of
// fields than its header, or a cell holding a separator, is refused, never written.
TEST(CsvTable, WritesRowsOfTheHeadersWidthAndRefusesOthers) {
  CsvTable t({"name", "x", "n", "exact"});
  t.Row().Text("a").Number(0.1234567890123).Integer(3).Exact(0.15);
  t.Row().Text("b").Number(std::nan("")).Integer(-1).Exact(1e-300);
  EXPECT_EQ(t.ToString(), "name,x,n,exact\na,0.123456789,3,0.15\nb,,-1,1e-300\n");
  CsvTable short_row({"a", "b"});
  short_row.Row().Integer(1);
  EXPECT_THROW(short_row.ToString(), std::logic_error);
  EXPECT_THROW(short_row.Row(), std::logic_error);
  CsvTable long_row({"a"});
  long_row.Row().Integer(1);
  EXPECT_THROW(long_row.Integer(2), std::logic_error);
  CsvTable cells({"a"});
  EXPECT_THROW(cells.Row().Text("x,y"), std::logic_error);
  EXPECT_THROW(CsvTable({"a\nb"}), std::logic_error);
  EXPECT_THROW(CsvTable({"a"}).Integer(1), std::logic_error);  // before the first Row()
}

}  // namespace
}  // namespace smclab::core
