// Column look-up and row locations of raw matrices (see raw_table.h).
#include "io/raw_table.h"

#include <cctype>

namespace aeroid {

int RawMatrix::FindColumn(const std::string& name) const {
  for (size_t i = 0; i < column_names.size(); ++i)
    if (column_names[i] == name) return static_cast<int>(i);
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string want = lower(name);
  for (size_t i = 0; i < column_names.size(); ++i)
    if (lower(column_names[i]) == want) return static_cast<int>(i);
  return -1;
}

std::string RawMatrix::RowWhere(const std::string& file, int row) const {
  if (row >= 0 && row < static_cast<int>(row_lines.size()))
    return file + ":" + std::to_string(row_lines[row]);
  return file + " row " + std::to_string(row + 1);
}

}  // namespace aeroid
