// Text from files made safe for messages and JSON: invalid UTF-8 replaced, excerpts short and
// printable, and JSON text that never throws on bytes that are not UTF-8.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/json_text.h"
#include "engine/io/text_excerpt.h"

namespace atlas {
namespace {

TEST(TextExcerpt, InvalidUtf8BecomesTheReplacementCharacter) {
  EXPECT_EQ(valid_utf8("ok \xff!"), "ok \xEF\xBF\xBD!");
  EXPECT_EQ(valid_utf8("\xC3\xA9t\xC3\xA9"), "\xC3\xA9t\xC3\xA9");                // é, kept
  EXPECT_EQ(valid_utf8("\xC3"), "\xEF\xBF\xBD");                                  // a cut sequence
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate, per byte
  EXPECT_EQ(valid_utf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");                  // an overlong '/'
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80").find("\xF4"), std::string::npos);      // past U+10FFFF
  EXPECT_TRUE(is_valid_utf8("\xF0\x9F\x98\x80"));                                 // an emoji
  EXPECT_FALSE(is_valid_utf8("a\xfe"));
}

TEST(TextExcerpt, ExcerptsAreShortPrintableAndQuoted) {
  EXPECT_EQ(quoted_excerpt("0xyz"), "'0xyz'");
  EXPECT_EQ(quoted_excerpt("\xff\x01\n"), "'\\xFF\\x01\\x0A'");
  EXPECT_EQ(quoted_excerpt("abcdefghij", 4), "'abcd...'");
  EXPECT_EQ(quoted_excerpt("\xC3\xA9\xC3\xA9\xC3\xA9", 2), "'\xC3\xA9\xC3\xA9...'");  // characters, not bytes
}

TEST(JsonText, InvalidBytesNeverThrowAndComeOutAsValidUtf8) {
  const nlohmann::json doc = {{"error", std::string("bad.obj: '\xff' is not a number")}, {"n", 1}};
  EXPECT_THROW((void)doc.dump(), nlohmann::json::type_error);  // what ended whole runs
  const std::string text = json_text(doc);
  EXPECT_TRUE(is_valid_utf8(text));
  EXPECT_EQ(nlohmann::json::parse(text)["error"], "bad.obj: '\xEF\xBF\xBD' is not a number");
  EXPECT_EQ(json_ascii_text(doc).find_first_of("\x80\xff"), std::string::npos);
  EXPECT_EQ(json_sha256(nlohmann::json{{"a", 1}}), json_sha256(nlohmann::json::parse("{\"a\": 1}")));
}

}  // namespace
}  // namespace atlas
