// The delimited-text reader: header detection, delimiters, and the messages
// for ragged rows and text in number columns.
#include "io/delimited_reader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace aeroid {
namespace {

std::string MessageOf(const std::string& text, const DelimitedFormat& f = {}) {
  try {
    ParseDelimited(text, "m.csv", f);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DelimitedReader, ReadsACommaSeparatedFileWithAHeaderLine) {
  RawMatrix m = ParseDelimited("time,alpha,q\n0,0.1,1e-3\n0.05,0.2,-2.5E+1\n", "m.csv", {});
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 3);
  EXPECT_EQ(m.column_names, (std::vector<std::string>{"time", "alpha", "q"}));
  EXPECT_DOUBLE_EQ(m.at(1, 0), 0.05);
  EXPECT_DOUBLE_EQ(m.at(0, 2), 1e-3);
  EXPECT_DOUBLE_EQ(m.at(1, 2), -25.0);
  EXPECT_EQ(m.FindColumn("ALPHA"), 1);
  EXPECT_EQ(m.row_lines, (std::vector<int>{2, 3}));
}

TEST(DelimitedReader, DetectsAMultiLineHeaderWithNamesUnitsAndAStrayNumericLine) {
  // Like the ATTAS stall file: title lines, names, units, a blank line, then a
  // short numeric line that is not data (it has fewer fields than the rows).
  const std::string text =
      "Data file: x.cdf\n2 Variables plus time\n\n   T   A   B\n   s  DEG  M/S\n\n"
      "  0.0  1.1\n  0.00 1.0 2.0\n  0.04 1.5 +2.5\r\n\n";
  RawMatrix m = ParseDelimited(text, "s.asc", {});
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 3);
  EXPECT_EQ(m.column_names, (std::vector<std::string>{"T", "A", "B"}));
  EXPECT_EQ(m.column_units, (std::vector<std::string>{"s", "DEG", "M/S"}));
  EXPECT_DOUBLE_EQ(m.at(1, 2), 2.5);
  EXPECT_EQ(m.row_lines[0], 8);
}

TEST(DelimitedReader, ReadsHeaderlessWhitespaceColumnsInFortranExponentForm) {
  RawMatrix m =
      ParseDelimited("  0.0000000e+000  4.6400300e-001\n  4.0e-002 -9.38e+000\n", "f", {});
  ASSERT_EQ(m.rows, 2);
  EXPECT_TRUE(m.column_names.empty());
  EXPECT_DOUBLE_EQ(m.at(0, 1), 0.464003);
  EXPECT_DOUBLE_EQ(m.at(1, 1), -9.38);
}

TEST(DelimitedReader, HonoursAnExplicitHeaderLineCount) {
  DelimitedFormat f;
  f.header_lines = 2;
  RawMatrix m = ParseDelimited("1 2\n3 4\n5 6\n", "f", f);
  ASSERT_EQ(m.rows, 1);
  EXPECT_DOUBLE_EQ(m.at(0, 0), 5.0);
}

TEST(DelimitedReader, TakesEmptyCommaFieldsAndNanTextAsMissing) {
  RawMatrix m = ParseDelimited("t,a,b\n0,,1\n1,nan,NaN\n", "f", {});
  EXPECT_TRUE(std::isnan(m.at(0, 1)));
  EXPECT_TRUE(std::isnan(m.at(1, 1)));
  EXPECT_TRUE(std::isnan(m.at(1, 2)));
  EXPECT_DOUBLE_EQ(m.at(0, 2), 1.0);
}

TEST(DelimitedReader, RefusesARaggedRowNamingFileAndLine) {
  const std::string msg = MessageOf("t,a,b\n0,1,2\n1,2,3\n2,3\n3,4,5\n");
  EXPECT_NE(msg.find("m.csv:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 fields where 3"), std::string::npos) << msg;
}

TEST(DelimitedReader, RefusesTextInANumberColumnNamingLineAndColumn) {
  const std::string msg = MessageOf("t,a,b\n0,1,2\n1,abc,3\n2,3,4\n");
  EXPECT_NE(msg.find("m.csv:3 column 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc'"), std::string::npos) << msg;
  const std::string ws = MessageOf("0 1 2\n1 2 3\n2 1.5x 4\n");
  EXPECT_NE(ws.find("m.csv:3 column 2"), std::string::npos) << ws;
}

TEST(DelimitedReader, RefusesAFileWithoutNumericRows) {
  const std::string msg = MessageOf("just,a,header\n");
  EXPECT_NE(msg.find("no rows of numbers"), std::string::npos) << msg;
}

TEST(DelimitedReader, ParsesSemicolonSeparatedFiles) {
  RawMatrix m = ParseDelimited("t;a\n0;1.5\n1;2.5\n", "f", {});
  ASSERT_EQ(m.cols, 2);
  EXPECT_DOUBLE_EQ(m.at(1, 1), 2.5);
}

}  // namespace
}  // namespace aeroid
