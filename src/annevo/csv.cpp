// CSV fields and records (annevo/csv.h).
#include "annevo/csv.h"

#include "annevo/error.h"

namespace annevo {

std::string csvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::vector<CsvRecord> parseCsvRecords(std::string_view text, const std::string& file) {
  std::vector<CsvRecord> records;
  CsvRecord record;
  std::string field;
  bool quoted = false, fieldStarted = false;
  int line = 1;
  record.line = 1;
  auto endRecord = [&] {
    record.fields.push_back(field);
    field.clear();
    fieldStarted = false;
    records.push_back(std::move(record));
    record = CsvRecord{};
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      if (!field.empty()) throw UserError("a quote inside an unquoted field (RFC 4180)", file, line);
      quoted = fieldStarted = true;
    } else if (c == ',') {
      record.fields.push_back(field);
      field.clear();
      fieldStarted = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      endRecord();
      record.line = ++line;
    } else if (c == '\0') {
      throw UserError("binary data (a NUL byte); expected a CSV text file", file, line);
    } else {
      field += c;
    }
  }
  if (quoted) throw UserError("a quoted field is not closed", file, record.line);
  if (!field.empty() || fieldStarted || !record.fields.empty()) endRecord();
  return records;
}

}  // namespace annevo
