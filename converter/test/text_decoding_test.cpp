#include "text_decoding.h"

#include <gtest/gtest.h>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

std::string bytes(std::initializer_list<int> b) {
  std::string s;
  for (int c : b) s += static_cast<char>(c);
  return s;
}

TEST(DecodeText, PlainUtf8PassesThrough) {
  const auto d = decode_text("v 1 2 3\n", "f");
  EXPECT_EQ(d.text, "v 1 2 3\n");
  EXPECT_EQ(d.encoding, "UTF-8");
}

TEST(DecodeText, Utf8ByteOrderMarkIsStripped) { EXPECT_EQ(decode_text(bytes({0xEF, 0xBB, 0xBF, 'v'}), "f").text, "v"); }

TEST(DecodeText, Utf16BigEndianWithCrlf) {
  const auto d = decode_text(bytes({0xFE, 0xFF, 0, 'v', 0, ' ', 0, '1', 0, '\r', 0, '\n', 0x00, 0xE9}), "f");
  EXPECT_EQ(d.text, "v 1\r\n\xC3\xA9");
  EXPECT_EQ(d.encoding, "UTF-16BE");
}

TEST(DecodeText, Utf16LittleEndianSurrogatePair) {
  // U+1F600 is D83D DE00.
  const auto d = decode_text(bytes({0xFF, 0xFE, 'a', 0, 0x3D, 0xD8, 0x00, 0xDE}), "f");
  EXPECT_EQ(d.text, "a\xF0\x9F\x98\x80");
}

TEST(DecodeText, BrokenUtf16IsAnError) {
  EXPECT_THROW(decode_text(bytes({0xFE, 0xFF, 0, 'a', 0}), "f"), InputError);           // odd length
  EXPECT_THROW(decode_text(bytes({0xFE, 0xFF, 0xD8, 0x3D, 0, 'a'}), "f"), InputError);  // lone high surrogate
}

TEST(DecodeText, InvalidUtf8IsReadAsLatin1) {
  const auto d = decode_text("usemtl K\xE4se\n", "f");
  EXPECT_EQ(d.encoding, "Latin-1");
  EXPECT_EQ(d.text, "usemtl K\xC3\xA4se\n");
  EXPECT_TRUE(is_valid_utf8(d.text));
}

TEST(IsValidUtf8, RejectsOverlongTruncatedAndSurrogates) {
  EXPECT_TRUE(is_valid_utf8("plain \xC3\xA9 \xF0\x9F\x98\x80"));
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));      // overlong '/'
  EXPECT_FALSE(is_valid_utf8("ab\xE2\x82"));    // truncated
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));  // encoded surrogate
}

}  // namespace
}  // namespace texmesh
