// Delimited-text reader (see delimited_reader.h): one read of the whole file,
// header detection, then a hand-rolled row loop around std::from_chars.
#include "io/delimited_reader.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "core/sha256.h"

namespace aeroid {
namespace {

struct Line {
  const char* begin = nullptr;
  const char* end = nullptr;
  int number = 0;  // 1-based
};

class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  bool Next(Line* out) {
    if (p_ >= end_) return false;
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', end_ - p_));
    const char* le = nl ? nl : end_;
    out->begin = p_;
    out->end = (le > p_ && le[-1] == '\r') ? le - 1 : le;
    out->number = ++line_;
    p_ = nl ? nl + 1 : end_;
    return true;
  }

 private:
  const char* p_;
  const char* end_;
  int line_ = 0;
};

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool IsBlank(const Line& l) {
  for (const char* p = l.begin; p < l.end; ++p)
    if (!IsSpace(*p)) return false;
  return true;
}

char DelimiterChar(Delimiter d) {
  return d == Delimiter::kComma ? ',' : d == Delimiter::kSemicolon ? ';' : ' ';
}

Delimiter GuessDelimiter(const Line& l) {
  if (std::memchr(l.begin, ',', l.end - l.begin)) return Delimiter::kComma;
  if (std::memchr(l.begin, ';', l.end - l.begin)) return Delimiter::kSemicolon;
  return Delimiter::kWhitespace;
}

// Parses one number at p (a leading '+' allowed); advances p past it.
inline bool ParseNumber(const char*& p, const char* end, double* v) {
  const char* s = p;
  if (s < end && *s == '+') ++s;
  auto r = std::from_chars(s, end, *v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars refuses subnormal / overflowing text; keep the sign and
    // magnitude class. r.ptr is past the number it matched: only that part
    // goes to strtod, so "1e400x" stops before the 'x' (the caller then sees
    // text where a number ended) instead of the whole field becoming +Inf.
    const double sign = (*s == '-') ? -1.0 : 1.0;
    const std::string tmp(s, r.ptr);
    *v = std::strtod(tmp.c_str(), nullptr);
    if (*v == 0.0 && sign < 0) *v = -0.0;
    p = r.ptr;
    return true;
  }
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  return true;
}

bool IsNumberToken(std::string_view t) {
  const char* p = t.data();
  double v;
  return !t.empty() && ParseNumber(p, t.data() + t.size(), &v) && p == t.data() + t.size();
}

std::vector<std::string> Tokens(const Line& l, Delimiter d) {
  std::vector<std::string> out;
  const char* p = l.begin;
  if (d == Delimiter::kWhitespace) {
    while (p < l.end) {
      while (p < l.end && IsSpace(*p)) ++p;
      const char* s = p;
      while (p < l.end && !IsSpace(*p)) ++p;
      if (p > s) out.emplace_back(s, p);
    }
    return out;
  }
  const char delim = DelimiterChar(d);
  while (true) {
    const char* s = p;
    while (p < l.end && *p != delim) ++p;
    const char* a = s;
    const char* b = p;
    while (a < b && (IsSpace(*a) || *a == '"')) ++a;
    while (b > a && (IsSpace(b[-1]) || b[-1] == '"')) --b;
    out.emplace_back(a, b);
    if (p >= l.end) break;
    ++p;
  }
  return out;
}

// Field count of a line if every field is a number (or, between commas or
// semicolons, empty: a missing value), else -1.
int NumericFieldCount(const Line& l, Delimiter d) {
  auto t = Tokens(l, d);
  int numbers = 0;
  for (const auto& s : t) {
    if (s.empty() && d != Delimiter::kWhitespace) continue;
    if (!IsNumberToken(s)) return -1;
    ++numbers;
  }
  return numbers > 0 ? static_cast<int>(t.size()) : -1;
}

std::string TokenAt(const char* p, const char* end, char delim) {
  const char* e = p;
  while (e < end && *e != delim && !(delim == ' ' && IsSpace(*e))) ++e;
  std::string s(p, e);
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return s;
}

[[noreturn]] void FieldCountError(const std::string& where, const Line& l, int got, int want,
                                  int first_line) {
  throw InputError(where + ":" + std::to_string(l.number),
                   "row has " + std::to_string(got) + " fields where " + std::to_string(want) +
                       " are expected (as on line " + std::to_string(first_line) + ")",
                   "Repair or remove the ragged row (a truncated or merged line)");
}

// Appends the fields of one data line to `out`; throws on text or a wrong count.
void ParseRow(const Line& l, Delimiter d, int expected, int first_line, const std::string& where,
              std::vector<double>* out) {
  const char* p = l.begin;
  const char* e = l.end;
  int n = 0;
  if (d == Delimiter::kWhitespace) {
    while (true) {
      while (p < e && IsSpace(*p)) ++p;
      if (p >= e) break;
      double v;
      const char* s = p;
      if (!ParseNumber(p, e, &v) || (p < e && !IsSpace(*p))) {
        throw InputError(
            where + ":" + std::to_string(l.number) + " column " + std::to_string(n + 1),
            "'" + TokenAt(s, e, ' ') + "' is not a number",
            "Every data field must be a number (NaN allowed); fix the file or "
            "set header_lines in the channel map if this is a header line");
      }
      if (n < expected) out->push_back(v);
      ++n;
    }
  } else {
    const char delim = DelimiterChar(d);
    while (true) {
      while (p < e && IsSpace(*p)) ++p;
      double v = std::numeric_limits<double>::quiet_NaN();  // empty field: missing
      const char* s = p;
      if (p < e && *p != delim) {
        if (!ParseNumber(p, e, &v)) p = s;
        while (p < e && IsSpace(*p)) ++p;
        if (p == s || (p < e && *p != delim)) {
          throw InputError(
              where + ":" + std::to_string(l.number) + " column " + std::to_string(n + 1),
              "'" + TokenAt(s, e, delim) + "' is not a number",
              "Every data field must be a number, NaN or empty; fix the file");
        }
      }
      if (n < expected) out->push_back(v);
      ++n;
      if (p >= e) break;
      ++p;  // the delimiter
    }
  }
  if (n != expected) FieldCountError(where, l, n, expected, first_line);
}

}  // namespace

Delimiter ParseDelimiterName(const std::string& name, const std::string& where) {
  if (name == "auto") return Delimiter::kAuto;
  if (name == "comma" || name == ",") return Delimiter::kComma;
  if (name == "semicolon" || name == ";") return Delimiter::kSemicolon;
  if (name == "whitespace" || name == " " || name == "tab") return Delimiter::kWhitespace;
  throw InputError(where, "unknown delimiter '" + name + "'",
                   "Use \"auto\", \"comma\", \"semicolon\" or \"whitespace\"");
}

RawMatrix ParseDelimited(std::string_view text, const std::string& where,
                         const DelimitedFormat& format) {
  // 1. Find the first data line (and with it the header lines and the delimiter).
  std::vector<Line> header;
  Line first{};
  Delimiter delim = format.delimiter;
  int ncols = -1;
  {
    LineCursor cur(text);
    Line l;
    if (format.header_lines >= 0) {
      while (static_cast<int>(header.size()) < format.header_lines && cur.Next(&l))
        header.push_back(l);
      while (cur.Next(&l) && IsBlank(l)) {
      }
      if (l.number <= format.header_lines || IsBlank(l) || !l.begin)
        throw InputError(
            where,
            "no data rows after the " + std::to_string(format.header_lines) + " header lines",
            "Check header_lines in the channel map");
      first = l;
      if (delim == Delimiter::kAuto) delim = GuessDelimiter(l);
      ncols = static_cast<int>(Tokens(l, delim).size());
    } else {
      constexpr int kMaxHeaderLines = 1000;
      std::vector<Line> seen;
      while (cur.Next(&l) && l.number <= kMaxHeaderLines + 1) {
        if (IsBlank(l)) {
          seen.push_back(l);
          continue;
        }
        Delimiter d = delim == Delimiter::kAuto ? GuessDelimiter(l) : delim;
        int n = NumericFieldCount(l, d);
        if (n > 0) {
          LineCursor look = cur;  // peek at the next non-blank line
          Line next;
          bool has_next = false;
          while (look.Next(&next))
            if (!IsBlank(next)) {
              has_next = true;
              break;
            }
          // The next row has as many fields (it may still hold a bad value,
          // reported below with its line); a short numeric line followed by
          // wider rows is part of the header.
          if (!has_next || static_cast<int>(Tokens(next, d).size()) == n) {
            first = l;
            delim = d;
            ncols = n;
            break;
          }
        }
        seen.push_back(l);
      }
      if (ncols < 0)
        throw InputError(where,
                         "no rows of numbers found (looked at the first " +
                             std::to_string(kMaxHeaderLines) + " lines)",
                         "Check that this is a delimited data file; set header_lines in the "
                         "channel map if its header is longer");
      header = std::move(seen);
    }
  }

  RawMatrix m;
  m.cols = ncols;

  // 2. Column names and units from the header.
  auto header_tokens = [&](int line_no) -> std::vector<std::string> {
    for (const Line& h : header)
      if (h.number == line_no) return Tokens(h, delim);
    throw InputError(where, "header line " + std::to_string(line_no) + " does not exist",
                     "Check names_line / units_line in the channel map");
  };
  // Auto: the header lines with one field per column and some text are the
  // candidates; the last two adjacent ones are names and units, else the last
  // one gives the names.
  int names_line = format.names_line;
  int auto_units_line = -1;
  if (names_line == 0) {
    names_line = -1;
    std::vector<int> candidates;
    for (const Line& h : header) {
      auto t = Tokens(h, delim);
      if (static_cast<int>(t.size()) == ncols &&
          std::any_of(t.begin(), t.end(), [](const auto& s) { return !IsNumberToken(s); }))
        candidates.push_back(h.number);
    }
    for (size_t i = 0; i + 1 < candidates.size(); ++i)
      if (candidates[i + 1] == candidates[i] + 1) {
        names_line = candidates[i];
        auto_units_line = candidates[i + 1];
      }
    if (names_line < 0 && !candidates.empty()) names_line = candidates.back();
  }
  if (names_line > 0) {
    m.column_names = header_tokens(names_line);
    if (static_cast<int>(m.column_names.size()) != ncols)
      throw InputError(where + ":" + std::to_string(names_line),
                       "header names " + std::to_string(m.column_names.size()) +
                           " columns but the data rows have " + std::to_string(ncols),
                       "Fix the header or set names_line = -1 in the channel map");
    int units_line = format.units_line;
    if (units_line == 0) units_line = auto_units_line;
    if (units_line > 0) {
      m.column_units = header_tokens(units_line);
      if (static_cast<int>(m.column_units.size()) != ncols) m.column_units.clear();
    }
  }

  // 3. The data rows.
  // Reserved for the rows the line count promises, but never more values than
  // the text has bytes (each field takes at least one, its delimiter or
  // newline): blank lines after a wide row once made this rows x columns.
  const size_t est_rows =
      static_cast<size_t>(std::count(first.begin, text.data() + text.size(), '\n')) + 1;
  std::vector<double> rowmajor;
  rowmajor.reserve(std::min(est_rows * static_cast<size_t>(ncols),
                            static_cast<size_t>(text.data() + text.size() - first.begin) + 1));
  m.row_lines.reserve(est_rows);
  {
    LineCursor cur(std::string_view(first.begin, text.data() + text.size() - first.begin));
    Line l;
    const int offset = first.number - 1;
    while (cur.Next(&l)) {
      l.number += offset;
      if (IsBlank(l)) continue;
      ParseRow(l, delim, ncols, first.number, where, &rowmajor);
      m.row_lines.push_back(l.number);
    }
  }
  m.rows = static_cast<int>(m.row_lines.size());
  m.values.resize(rowmajor.size());
  for (int r = 0; r < m.rows; ++r) {
    const double* src = rowmajor.data() + static_cast<size_t>(r) * ncols;
    for (int c = 0; c < ncols; ++c) m.values[static_cast<size_t>(c) * m.rows + r] = src[c];
  }
  return m;
}

std::string ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    throw InputError(path, "cannot open file: " + std::string(std::strerror(errno)),
                     "Check the path and permissions");
  std::string data;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    long size = std::ftell(f);
    if (size > 0) data.resize(static_cast<size_t>(size));
    std::fseek(f, 0, SEEK_SET);
  }
  size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), f);
  bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad || got != data.size())
    throw InputError(path, "read error", "Check that the file is complete and readable");
  return data;
}

RawFile ReadDelimitedFile(const std::string& path, const DelimitedFormat& format) {
  RawFile raw;
  raw.path = path;
  std::string text = ReadWholeFile(path);
  raw.bytes = static_cast<int64_t>(text.size());
  raw.sha256 = Sha256Hex(text);
  raw.variables.emplace("", ParseDelimited(text, path, format));
  return raw;
}

}  // namespace aeroid
