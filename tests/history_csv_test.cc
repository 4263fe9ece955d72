#include "sges/history_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "scratch_dir.h"
#include "sges/driver.h"

namespace sges {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (sges_test::ScratchDir("history_csv") / name).string();
  std::ofstream(path) << text;
  return path;
}

// Equal as stored: the same bits, or both NaN (an empty field).
void ExpectSameDouble(double a, double b, const std::string& what) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b)) << what << ": " << b;
  } else {
    EXPECT_EQ(a, b) << what;
    EXPECT_EQ(std::signbit(a), std::signbit(b)) << what;
  }
}

TEST(HistoryCsv, RoundTripsEveryFieldBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<IterationRecord> rows(4);
  rows[0] = {0, 0, 1234.5678901234567, nan, nan, nan, nan, 0.0};
  rows[1] = {1, 100, 1.0 / 3.0, 0.5, 0.36, -0.123456789012345678, nan, 1e-300};
  rows[2] = {2, 200, 4.9e-324, 1.0, 0.0, 1.0, 6.02214076e23, 12.75};
  rows[3] = {999999, 99999900, inf, -0.0, 1.0 / 7.0, std::nextafter(1.0, 0.0), 1.7976931348623157e308, 3.5};
  const std::string path = (sges_test::ScratchDir("history_csv") / "round_trip.csv").string();
  WriteHistoryCsvFile(path, rows);
  const std::vector<IterationRecord> back = ReadHistoryCsvFile(path);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string row = "row " + std::to_string(i);
    EXPECT_EQ(back[i].iteration, rows[i].iteration) << row;
    EXPECT_EQ(back[i].evaluations, rows[i].evaluations) << row;
    ExpectSameDouble(rows[i].loss, back[i].loss, row + " loss");
    ExpectSameDouble(rows[i].alpha, back[i].alpha, row + " alpha");
    ExpectSameDouble(rows[i].subspace_fraction, back[i].subspace_fraction, row + " subspace_fraction");
    ExpectSameDouble(rows[i].cosine, back[i].cosine, row + " cosine");
    ExpectSameDouble(rows[i].variance, back[i].variance, row + " variance");
    ExpectSameDouble(rows[i].seconds, back[i].seconds, row + " seconds");
  }
}

TEST(HistoryCsv, WritesTheHeaderAndLeavesUnknownFieldsEmpty) {
  std::vector<IterationRecord> rows(1);
  rows[0].iteration = 3;
  rows[0].evaluations = 300;
  rows[0].loss = 0.25;
  rows[0].seconds = 1.5;
  std::ostringstream out;
  WriteHistoryCsv(out, rows);
  EXPECT_EQ(out.str(), std::string(HistoryCsvHeader()) + "\n3,300,0.25,,,,,1.5\n");
}

TEST(HistoryCsv, RejectsMalformedFilesNamingTheLine) {
  const std::string header = std::string(HistoryCsvHeader()) + "\n";
  struct Case {
    std::string name, text, message;
  };
  const std::vector<Case> cases = {
      {"no_header.csv", "0,0,1,,,,,0\n", ":1: expected the header"},
      {"empty.csv", "", ":1: expected the header"},
      {"short_row.csv", header + "0,0,1,,,,,0\n1,100,2,,,,\n", ":3: expected 8 fields, got 7"},
      {"long_row.csv", header + "0,0,1,,,,,0,9\n", ":2: expected 8 fields, got 9"},
      {"not_a_number.csv", header + "0,0,1x,,,,,0\n", ":2: not a number: '1x'"},
  };
  for (const Case& c : cases) {
    const std::string path = Write(c.name, c.text);
    try {
      ReadHistoryCsvFile(path);
      ADD_FAILURE() << c.name << ": no exception";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + c.message), std::string::npos) << c.name << ": " << what;
    }
  }
  EXPECT_THROW(ReadHistoryCsvFile((sges_test::ScratchDir("history_csv") / "never_written.csv").string()),
               std::runtime_error);
}

TEST(HistoryCsv, SkipsBlankLines) {
  const std::string path =
      Write("blank_lines.csv", std::string(HistoryCsvHeader()) + "\n0,0,1,,,,,0\n\n1,100,0.5,,,,,0.25\n\n");
  const std::vector<IterationRecord> rows = ReadHistoryCsvFile(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].evaluations, 100);
  EXPECT_EQ(rows[1].loss, 0.5);
}

// The appender writes the rows it starts from, then one flushed line per row, which the reader reads back;
// the reader stops after max_rows rows, so a line a killed run left half-written after them is not read.
TEST(HistoryCsv, AppenderWritesRowByRowAndTheReaderCanStopEarly) {
  const std::string path = (sges_test::ScratchDir("history_csv") / "appended.csv").string();
  std::vector<IterationRecord> rows(3);
  for (int i = 0; i < 3; ++i) rows[i] = {i, 10 * i, 1.0 / (i + 1), 0.5, 0.25, 0.125, 2.0, 0.5 * i};
  {
    HistoryCsvAppender out(path, {rows[0]});
    out.Append(rows[1]);
    // Flushed at once: readable before the appender is gone.
    EXPECT_EQ(ReadHistoryCsvFile(path).size(), 2u);
    out.Append(rows[2]);
  }
  std::ofstream(path, std::ios::app) << "3,30,0.2";  // half a row
  EXPECT_THROW(ReadHistoryCsvFile(path), std::runtime_error);
  const std::vector<IterationRecord> back = ReadHistoryCsvFile(path, 3);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(back[i].SameAs(rows[i])) << i;
  EXPECT_EQ(back[2].seconds, 1.0);
  EXPECT_EQ(ReadHistoryCsvFile(path, 1).size(), 1u);
  // Starting again from fewer rows truncates the file to them.
  { HistoryCsvAppender again(path, {rows[0]}); }
  EXPECT_EQ(ReadHistoryCsvFile(path).size(), 1u);
}

}  // namespace
}  // namespace sges
