// annevo/csv.h: fields are quoted exactly when RFC 4180 needs it, and what
// the writer writes the reader reads back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "annevo/csv.h"
#include "annevo/error.h"

namespace {

TEST(Csv, AFieldIsQuotedOnlyWhenItHoldsACommaAQuoteOrALineBreak) {
  EXPECT_EQ(annevo::csvField("r0"), "r0");
  EXPECT_EQ(annevo::csvField(""), "");
  EXPECT_EQ(annevo::csvField("r,0"), "\"r,0\"");
  EXPECT_EQ(annevo::csvField("a\"b"), "\"a\"\"b\"");
  EXPECT_EQ(annevo::csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(annevo::csvField("cr\r"), "\"cr\r\"");
  EXPECT_EQ(annevo::csvField("\""), "\"\"\"\"");
}

TEST(Csv, WrittenFieldsReadBackWithTheirLines) {
  const std::vector<std::string> names = {"r,0", "a\"b", "plain", "two\nlines", "", ",\"\r\n"};
  std::string text = "robot,x\n";
  for (const std::string& n : names) text += annevo::csvField(n) + ",1\n";
  const std::vector<annevo::CsvRecord> records = annevo::parseCsvRecords(text, "t.csv");
  ASSERT_EQ(records.size(), names.size() + 1);
  EXPECT_EQ(records[0].fields, (std::vector<std::string>{"robot", "x"}));
  int line = 2;
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(records[i + 1].fields, (std::vector<std::string>{names[i], "1"})) << i;
    EXPECT_EQ(records[i + 1].line, line) << i;
    for (char c : names[i]) line += c == '\n' ? 1 : 0;
    ++line;
  }
  // CRLF ends records as LF does; no newline at the end is fine.
  const auto crlf = annevo::parseCsvRecords("a,b\r\n1,2", "t.csv");
  ASSERT_EQ(crlf.size(), 2u);
  EXPECT_EQ(crlf[1].fields, (std::vector<std::string>{"1", "2"}));
}

TEST(Csv, BrokenQuotingIsAnErrorNamingFileAndLine) {
  try {
    annevo::parseCsvRecords("a,b\n1,x\"y\n", "t.csv");
    FAIL() << "no error";
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), "t.csv");
    EXPECT_EQ(e.line(), 2);
  }
  try {
    annevo::parseCsvRecords("a,b\n\"open,2\n3,4\n", "t.csv");
    FAIL() << "no error";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
