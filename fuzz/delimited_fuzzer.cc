// Fuzz target: the delimited-text reader (io/delimited_reader.h) under its
// auto-detection and under three explicit formats, as channel maps set them.
#include "fuzz_support.h"
#include "io/delimited_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  const std::string_view text = fuzz::AsText(data, size);
  DelimitedFormat formats[4];
  formats[1].delimiter = Delimiter::kComma;
  formats[1].header_lines = 1;
  formats[2].delimiter = Delimiter::kWhitespace;
  formats[2].header_lines = 0;
  formats[2].names_line = -1;
  formats[3].delimiter = Delimiter::kSemicolon;
  formats[3].header_lines = 2;
  formats[3].names_line = 1;
  formats[3].units_line = 2;
  for (const DelimitedFormat& f : formats) {
    fuzz::Expect([&] {
      const RawMatrix m = ParseDelimited(text, "fuzz.csv", f);
      // What the ingest relies on: a full rows x cols matrix, one line number per row.
      if (m.rows < 0 || m.cols <= 0 ||
          m.values.size() != static_cast<size_t>(m.rows) * static_cast<size_t>(m.cols) ||
          m.row_lines.size() != static_cast<size_t>(m.rows) ||
          (!m.column_names.empty() && m.column_names.size() != static_cast<size_t>(m.cols)))
        __builtin_trap();
    });
  }
  return 0;
}
