// The one reader of a glTF file's container, used before any parser sees the bytes (validate, inspect,
// extract, stream, the converter's read-back): a .gltf is its JSON text; a GLB's header and chunks are
// checked (magic, version 2, total length, chunk types, chunk bounds). JSON is parsed only within a
// nesting depth, since JSON parsers (nlohmann's, tinygltf's) recurse per level: a 40 KB file of nested
// arrays would otherwise overflow the stack.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "texmesh/reader_limits.h"

namespace texmesh {

struct GltfContainer {
  bool glb = false;
  std::string jsonText;
  bool hasBin = false;        // a GLB with a BIN chunk
  std::uint64_t binOffset = 0;  // its data's offset in the file
  std::uint64_t binLength = 0;
};

// `name` names the file in messages. Throws UserError ("<name>: not a valid GLB: <why>", or a JSON text
// longer than kMaxJsonBytes).
GltfContainer split_gltf_container(std::span<const std::uint8_t> bytes, const std::string& name);

// Throws UserError when `text` nests arrays and objects deeper than kMaxJsonDepth (strings skipped).
void check_json_depth(std::string_view text, const std::string& name);

// The JSON of a glTF file, depth checked first. Throws UserError naming the byte where parsing failed.
nlohmann::json parse_gltf_json(const std::string& text, const std::string& name);

// Throws UserError when the buffers `doc` declares exceed kMaxBufferBytes together, or one declares a
// byteLength that is not a non-negative integer; before any reader allocates or fetches them.
void check_declared_buffer_bytes(const nlohmann::json& doc, const std::string& name);

}  // namespace texmesh
