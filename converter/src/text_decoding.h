// Turns the bytes of a text file into UTF-8: strips a UTF-8 byte-order mark, transcodes UTF-16 (either
// byte order, recognised by its mark) and reads text that is not valid UTF-8 as Latin-1, since real
// exporters write all of these and glTF's JSON must be UTF-8.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace texmesh {

struct DecodedText {
  std::string text;      // UTF-8
  std::string encoding;  // what the bytes were: "UTF-8", "UTF-16BE", "UTF-16LE" or "Latin-1"
};

// Throws InputError (naming `file`) on malformed UTF-16.
DecodedText decode_text(std::string bytes, const std::string& file);

bool is_valid_utf8(std::string_view s);

// Reads a whole file; throws InputError when it cannot be opened or exceeds `max_bytes`.
std::string read_file_bytes(const std::string& path, std::uint64_t max_bytes);

}  // namespace texmesh
