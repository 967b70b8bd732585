#include "texmesh/gltf_container.h"

#include <cstring>

#include "texmesh/user_error.h"

namespace texmesh {

namespace {

std::uint32_t le32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

constexpr std::uint32_t kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

}  // namespace

GltfContainer split_gltf_container(std::span<const std::uint8_t> bytes, const std::string& name) {
  GltfContainer d;
  d.glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  auto check_json_bytes = [&](std::uint64_t n) {
    if (n > kMaxJsonBytes)
      throw UserError(name + ": its JSON is " + std::to_string(n) + " bytes, more than a reader takes (" + std::to_string(kMaxJsonBytes >> 20) + " MiB)");
  };
  if (!d.glb) {
    check_json_bytes(bytes.size());
    d.jsonText.assign(bytes.begin(), bytes.end());
    return d;
  }
  auto bad = [&](const std::string& why) { return UserError(name + ": not a valid GLB: " + why); };
  if (bytes.size() < 20) throw bad("shorter than its header");
  if (le32(&bytes[4]) != 2) throw bad("version " + std::to_string(le32(&bytes[4])) + ", not 2");
  if (le32(&bytes[8]) != bytes.size()) throw bad("header says " + std::to_string(le32(&bytes[8])) + " bytes, the file has " + std::to_string(bytes.size()));
  const std::uint64_t json_length = le32(&bytes[12]);
  if (le32(&bytes[16]) != kJsonChunk) throw bad("the first chunk is not JSON");
  if (20 + json_length > bytes.size()) throw bad("the JSON chunk runs past the end of the file");
  check_json_bytes(json_length);
  d.jsonText.assign(reinterpret_cast<const char*>(bytes.data()) + 20, std::size_t(json_length));
  const std::uint64_t at = 20 + json_length;
  if (at + 8 <= bytes.size()) {
    const std::uint64_t bin_length = le32(&bytes[at]);
    if (le32(&bytes[at + 4]) != kBinChunk) throw bad("the second chunk is not BIN");
    if (at + 8 + bin_length > bytes.size()) throw bad("the BIN chunk runs past the end of the file");
    d.hasBin = true;
    d.binOffset = at + 8;
    d.binLength = bin_length;
  }
  return d;
}

void check_json_depth(std::string_view text, const std::string& name) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) throw UserError(name + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
}

nlohmann::json parse_gltf_json(const std::string& text, const std::string& name) {
  check_json_depth(text, name);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UserError(name + ": not valid JSON (at byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double's range
    const std::string what = e.what();
    throw UserError(name + ": not valid JSON (" + what.substr(what.find(']') + 2) + ")");
  }
}

void check_declared_buffer_bytes(const nlohmann::json& doc, const std::string& name) {
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < doc["buffers"].size(); ++i) {
    const nlohmann::json& b = doc["buffers"][i];
    if (!b.is_object() || !b.contains("byteLength")) continue;  // the glTF reader names what is missing
    const nlohmann::json& n = b["byteLength"];
    const std::string at = name + ": /buffers/" + std::to_string(i) + "/byteLength";
    if (!n.is_number_unsigned() && !(n.is_number_integer() && n.get<std::int64_t>() >= 0)) throw UserError(at + ": must be a non-negative integer");
    const std::uint64_t bytes = n.get<std::uint64_t>();
    if (bytes > kMaxBufferBytes - total)
      throw UserError(at + ": the buffers declare more than a reader holds (" + std::to_string(kMaxBufferBytes >> 30) + " GiB in all)");
    total += bytes;
  }
}

}  // namespace texmesh
