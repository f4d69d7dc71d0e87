// The raw content of one flight-data file before any mapping: named numeric
// matrices ("variables"), columns stored contiguously. A delimited text file
// gives one matrix (variable name ""), with column names and units from its
// header where it has one; a MATLAB file gives one matrix per numeric variable
// (a vector is a one-column matrix). The channel map (io/channel_map.h) picks
// columns out of it by index, header name or variable name.
//   RawFile f = ReadDelimitedFile("hfb320_1_10.asc", DelimitedFormat{});
//   const RawMatrix& m = f.variables.at("");
//   double v = m.at(/*row=*/0, /*col=*/4);   // TASCG of the first sample
#pragma once

#include <map>
#include <string>
#include <vector>

namespace aeroid {

struct RawMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> values;             // column-major: values[col * rows + row]
  std::vector<std::string> column_names;  // from a header; empty when there is none
  std::vector<std::string> column_units;  // from a header units line; empty when none
  std::vector<int> row_lines;             // 1-based source line of each row (text files only)

  double at(int row, int col) const { return values[static_cast<size_t>(col) * rows + row]; }
  const double* column(int col) const { return values.data() + static_cast<size_t>(col) * rows; }
  // 0-based index of the header column of that name (exact, then case-insensitive), or -1.
  int FindColumn(const std::string& name) const;
  // "file:line" of a row when the line is known, else "file row N" (1-based).
  std::string RowWhere(const std::string& file, int row) const;
};

struct RawFile {
  std::string path;
  std::string sha256;  // of the file's bytes
  int64_t bytes = 0;   // file size
  std::map<std::string, RawMatrix> variables;
};

}  // namespace aeroid
