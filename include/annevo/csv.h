// annevo::csv — CSV as RFC 4180 has it, the one place every CSV writer and
// reader of annevo goes through (evaluations.csv, generations.csv, swarmsim
// --trace, annevo report): fields separated by commas, records by LF (CRLF
// and CR are read too); a field holding a comma, a double quote, CR or LF is
// written in double quotes with every double quote doubled, so a robot named
// `r,0` or `a"b` keeps its row intact.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace annevo {

// `text` as one CSV field: unchanged unless it holds , " CR or LF, then
// quoted ("a""b").
std::string csvField(std::string_view text);

struct CsvRecord {
  std::vector<std::string> fields;
  int line = 0;  // the line the record starts on (1-based)
};

// Every record of `text`; a trailing newline is optional. UserError naming
// `file` and the line for a quote inside an unquoted field, an unclosed
// quoted field or a NUL byte.
std::vector<CsvRecord> parseCsvRecords(std::string_view text, const std::string& file);

}  // namespace annevo
