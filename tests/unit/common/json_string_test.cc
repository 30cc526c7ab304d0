// The one JSON string implementation (core/common/json_string.h) and its two
// options: exact literals.
#include "core/common/json_string.h"

#include <string>

#include "gtest/gtest.h"

namespace relayplan {
namespace {

TEST(JsonStringTest, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString(""), "\"\"");
  EXPECT_EQ(JsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonString("\b\f\n\r\t"), "\"\\b\\f\\n\\r\\t\"");
  EXPECT_EQ(JsonString(std::string("\x01\x1f\0", 3)), "\"\\u0001\\u001f\\u0000\"");
  // By default the rest passes through: <, >, DEL and any byte >= 0x80.
  EXPECT_EQ(JsonString("<a>\x7f" "caf\xc3\xa9\xff"), "\"<a>\x7f" "caf\xc3\xa9\xff\"");
}

TEST(JsonStringTest, AngleBracketsAsProtobufPrintsThem) {
  EXPECT_EQ(JsonString("<a>", JsonStringOptions{.escape_angle_brackets = true}), "\"\\u003ca\\u003e\"");
}

TEST(JsonStringTest, SanitisedTextIsAlwaysValidUtf8) {
  const JsonStringOptions sanitise{.sanitise_utf8 = true};
  EXPECT_EQ(JsonString("caf\xc3\xa9", sanitise), "\"caf\xc3\xa9\"");             // valid UTF-8 kept
  EXPECT_EQ(JsonString("bad\xff\xc3", sanitise), "\"bad\\ufffd\\ufffd\"");       // invalid bytes replaced
  EXPECT_EQ(JsonString("\xed\xa0\x80", sanitise), "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate is invalid
  EXPECT_EQ(JsonString("\xc0\xaf", sanitise), "\"\\ufffd\\ufffd\"");             // overlong
  EXPECT_EQ(JsonString("\xf0\x9f\x98\x80\x7f", sanitise), "\"\xf0\x9f\x98\x80\\u007f\"");
}

TEST(JsonStringTest, AppendsToWhatIsThere) {
  std::string out = "{\"k\":";
  AppendJsonString("v", out);
  EXPECT_EQ(out, "{\"k\":\"v\"");
}

}  // namespace
}  // namespace relayplan
