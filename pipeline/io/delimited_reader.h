// Reader of delimited-text flight data: comma, semicolon or whitespace
// separated columns, with or without header lines (column names and units).
// The whole file is read at once and numbers are parsed with std::from_chars,
// so a large archive reads at disk speed rather than iostream speed.
//   DelimitedFormat f;                     // auto-detect delimiter and header
//   RawFile raw = ReadDelimitedFile("hfb320_1_10_withHeader.asc", f);
//   const RawMatrix& m = raw.variables.at("");   // 601 x 20, names T, DELV, ...
// A ragged row, text in a number column or a file without numeric rows is an
// InputError naming the file and line.
#pragma once

#include <string>
#include <string_view>

#include "io/raw_table.h"

namespace aeroid {

enum class Delimiter { kAuto, kComma, kSemicolon, kWhitespace };

struct DelimitedFormat {
  Delimiter delimiter = Delimiter::kAuto;  // kAuto: ',' or ';' if the first data row has one
  int header_lines = -1;  // lines before the first data row; -1: auto-detect (the first
                          // all-numeric line followed by a line with as many fields)
  int names_line = 0;     // 1-based line holding column names; 0: auto (first header line
                          // with one non-numeric field per column); -1: none
  int units_line = 0;     // 1-based line holding units; 0: auto (the next such line after
                          // the names); -1: none
};

// Parses text already in memory; `where` names it in messages (the file path).
RawMatrix ParseDelimited(std::string_view text, const std::string& where,
                         const DelimitedFormat& format);

// Reads and parses a file; the result holds one matrix under the name "".
RawFile ReadDelimitedFile(const std::string& path, const DelimitedFormat& format);

// Reads a whole file into memory with one read; InputError naming it if it cannot.
std::string ReadWholeFile(const std::string& path);

// Parses "auto", "comma", "semicolon", "whitespace" (or ",", ";"); InputError otherwise.
Delimiter ParseDelimiterName(const std::string& name, const std::string& where);

}  // namespace aeroid
