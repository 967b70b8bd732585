// Reading a bundle for validation without trusting it: the container and JSON are checked before any
// parser that could be misled sees them, URIs before any file is opened, byte ranges before tinygltf
// loads buffers; then the schemas (rule 1) and the semantic rules.
#include "texmesh/bundle_validation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include "bundle_rules.h"
#include "texmesh/bundle_uri.h"
#include "texmesh/gltf_container.h"
#include "schema_check.h"
#include "texmesh/gltf_file.h"
#include "texmesh/meshopt_copy.h"
#include "texmesh/reader_limits.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::uint8_t> read_file(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec || !fs::is_regular_file(file)) throw UserError(file.string() + ": cannot read the file");
  if (size > 0xFFFFFFF0u) throw UserError(file.string() + ": too large for a glTF file");
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint8_t> bytes(size);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) throw UserError(file.string() + ": cannot read the file");
  return bytes;
}


bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// Reads a non-negative integer member that the core glTF schema requires; the Khronos validator judges
// the core's other rules, we only need these to be safe to use.
bool get_count(const json& o, const char* key, std::uint64_t& out, std::uint64_t fallback = 0) {
  if (!o.contains(key)) {
    out = fallback;
    return true;
  }
  if (!o[key].is_number_unsigned() && !(o[key].is_number_integer() && o[key].get<std::int64_t>() >= 0)) return false;
  out = o[key].get<std::uint64_t>();
  return true;
}

std::uint64_t component_size(int type) {
  switch (type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
  }
  return 0;
}

std::uint64_t component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

// What a reader holds (texmesh/reader_limits.h), from the declared sizes alone, before anything is loaded:
// the buffers' byteLengths together (rule 11), each tiled texture's texels and all of them (rule 8).
bool check_reader_bounds(const json& root, const json& ext, RuleSink& sink) {
  const std::size_t before = sink.result().violations.size();
  if (root.contains("buffers") && root["buffers"].is_array()) {
    std::uint64_t total = 0;
    for (const json& b : root["buffers"]) {
      std::uint64_t length = 0;
      if (b.is_object() && get_count(b, "byteLength", length)) total = length > kMaxBufferBytes - std::min(total, kMaxBufferBytes) ? kMaxBufferBytes + 1 : total + length;
    }
    if (total > kMaxBufferBytes)
      sink.add(11, "/buffers", "the buffers declare more than a reader holds (" + std::to_string(kMaxBufferBytes >> 30) + " GiB in all)");
  }
  std::uint64_t texels = 0;
  const json& textures = ext.value("textures", json::array());
  for (std::size_t i = 0; i < textures.size(); ++i) {
    const std::uint64_t n = textures[i].value("width", std::uint64_t(0)) * textures[i].value("height", std::uint64_t(0));
    texels += n;
    const std::string at = kExtensionPointer + "/textures/" + std::to_string(i);
    if (n > kMaxTexturePixels) sink.add(8, at, std::to_string(n) + " texels, more than a reader holds (" + std::to_string(kMaxTexturePixels) + ")");
    else if (texels > kMaxBundleTexels) sink.add(8, at, "the textures hold more than " + std::to_string(kMaxBundleTexels) + " texels together, more than a reader holds");
  }
  return sink.result().violations.size() == before;
}

// Rule 11 for the core: buffer URIs and files, buffer views inside buffers, accessors inside views.
// Returns false when the bundle's buffers cannot be loaded safely.
bool check_byte_ranges(const json& root, const GltfContainer& doc, const fs::path& folder, RuleSink& sink) {
  const std::size_t before = sink.result().violations.size();
  std::vector<std::uint64_t> buffer_lengths;
  if (root.contains("buffers") && root["buffers"].is_array()) {
    for (std::size_t i = 0; i < root["buffers"].size(); ++i) {
      const json& b = root["buffers"][i];
      const std::string at = "/buffers/" + std::to_string(i);
      std::uint64_t length = 0;
      if (!b.is_object() || !get_count(b, "byteLength", length) || !b.contains("byteLength")) {
        sink.add(11, at + "/byteLength", "must be a non-negative integer");
        buffer_lengths.push_back(0);
        continue;
      }
      buffer_lengths.push_back(length);
      if (!b.contains("uri")) {
        if (!(doc.glb && i == 0)) sink.add(11, at, "has no uri and is not the GLB's BIN chunk");
        else if (length > doc.binLength) sink.add(11, at + "/byteLength", std::to_string(length) + " bytes, but the BIN chunk has " + std::to_string(doc.binLength));
        continue;
      }
      if (!b["uri"].is_string()) {
        sink.add(11, at + "/uri", "must be a string");
        continue;
      }
      const std::string uri = b["uri"].get<std::string>();
      if (is_data_uri(uri)) continue;
      if (const std::string p = relative_uri_problem(uri); !p.empty()) {
        sink.add(11, at + "/uri", p);
        continue;
      }
      std::error_code ec;
      const fs::path file = folder / uri_path(uri);
      ++sink.result().filesChecked;
      if (const std::string p = confined_file_problem(folder, file); !p.empty()) {
        sink.add(11, at + "/uri", "'" + uri + "' " + (p == "not found" ? "does not exist" : p));
        continue;
      }
      const auto size = fs::file_size(file, ec);
      if (ec) sink.add(11, at + "/uri", "'" + uri + "' does not exist");
      else if (size < length) sink.add(11, at + "/byteLength", std::to_string(length) + " bytes, but '" + uri + "' has " + std::to_string(size));
    }
  }
  std::vector<std::uint64_t> view_lengths;
  if (root.contains("bufferViews") && root["bufferViews"].is_array()) {
    for (std::size_t i = 0; i < root["bufferViews"].size(); ++i) {
      const json& v = root["bufferViews"][i];
      const std::string at = "/bufferViews/" + std::to_string(i);
      std::uint64_t buffer = 0, offset = 0, length = 0;
      view_lengths.push_back(0);
      if (!v.is_object() || !v.contains("buffer") || !get_count(v, "buffer", buffer) || buffer >= buffer_lengths.size()) {
        sink.add(11, at + "/buffer", "must name a buffer of the asset");
        continue;
      }
      if (!get_count(v, "byteOffset", offset) || !v.contains("byteLength") || !get_count(v, "byteLength", length)) {
        sink.add(11, at, "byteOffset and byteLength must be non-negative integers");
        continue;
      }
      if (offset > buffer_lengths[buffer] || length > buffer_lengths[buffer] - offset) {
        sink.add(11, at, "bytes [" + std::to_string(offset) + ", " + std::to_string(offset) + "+" + std::to_string(length) + ") lie outside buffer " +
                             std::to_string(buffer) + " (" + std::to_string(buffer_lengths[buffer]) + " bytes)");
        continue;
      }
      view_lengths.back() = length;
    }
  }
  if (root.contains("accessors") && root["accessors"].is_array()) {
    for (std::size_t i = 0; i < root["accessors"].size(); ++i) {
      const json& a = root["accessors"][i];
      const std::string at = "/accessors/" + std::to_string(i);
      if (!a.is_object() || !a.contains("bufferView")) continue;  // sparse-only or Draco: no bytes of its own
      std::uint64_t view = 0, offset = 0, count = 0;
      if (!get_count(a, "bufferView", view) || view >= view_lengths.size()) {
        sink.add(11, at + "/bufferView", "must name a buffer view of the asset");
        continue;
      }
      const std::uint64_t elem = (a.contains("componentType") && a["componentType"].is_number_integer() ? component_size(a["componentType"].get<int>()) : 0) *
                                 (a.contains("type") && a["type"].is_string() ? component_count(a["type"].get<std::string>()) : 0);
      if (elem == 0 || !get_count(a, "byteOffset", offset) || !get_count(a, "count", count) || count == 0) {
        sink.add(11, at, "componentType, type, byteOffset and count must be valid");
        continue;
      }
      std::uint64_t stride = elem;
      const json& v = root["bufferViews"][view];
      if (v.is_object() && v.contains("byteStride") && (!get_count(v, "byteStride", stride) || stride < elem)) {
        sink.add(11, "/bufferViews/" + std::to_string(view) + "/byteStride", "must be at least the element size of its accessors");
        continue;
      }
      // offset + stride * (count - 1) + elem <= view length, without overflow
      const std::uint64_t limit = view_lengths[view];
      if (offset > limit || elem > limit - offset || (count - 1) > (limit - offset - elem) / stride)
        sink.add(11, at, std::to_string(count) + " elements from byte " + std::to_string(offset) + " do not fit buffer view " + std::to_string(view) + " (" +
                             std::to_string(limit) + " bytes)");
    }
  }
  if (root.contains("images") && root["images"].is_array()) {
    for (std::size_t i = 0; i < root["images"].size(); ++i) {
      const json& img = root["images"][i];
      if (!img.is_object() || !img.contains("uri")) continue;
      const std::string at = "/images/" + std::to_string(i) + "/uri";
      if (!img["uri"].is_string()) {
        sink.add(11, at, "must be a string");
        continue;
      }
      const std::string uri = img["uri"].get<std::string>();
      if (is_data_uri(uri)) continue;
      if (const std::string p = relative_uri_problem(uri); !p.empty()) {
        sink.add(11, at, p);
        continue;
      }
      ++sink.result().filesChecked;
      if (const std::string p = confined_file_problem(folder, folder / uri_path(uri)); !p.empty()) sink.add(11, at, "'" + uri + "' " + (p == "not found" ? "does not exist" : p));
    }
  }
  return sink.result().violations.size() == before;
}

// Rule 11 for the extension's URI templates (every expansion stays inside the bundle) and the progressive stream's URI.
void check_templates(const json& ext, RuleSink& sink) {
  if (!ext.contains("textures")) return;
  for (std::size_t t = 0; t < ext["textures"].size(); ++t)
    for (const char* key : {"tileUri", "jpegTablesUri", "packUri"}) {
      const json& tex = ext["textures"][t];
      if (!tex.contains(key)) continue;
      // The placeholders expand to digits: check the template with digits in their place.
      const std::string written = tex[key].get<std::string>();
      std::string probe = written;
      for (const char* ph : {"{q}", "{x}", "{y}"})
        for (std::size_t p; (p = probe.find(ph)) != std::string::npos;) probe.replace(p, 3, "0");
      std::string problem = relative_uri_problem(probe);
      // The message quotes the template as written, not the probe.
      for (std::size_t p; (p = problem.find("'" + probe + "'")) != std::string::npos;) problem.replace(p, probe.size() + 2, "'" + written + "'");
      if (!problem.empty()) sink.add(11, kExtensionPointer + "/textures/" + std::to_string(t) + "/" + key, problem);
    }
  for (std::size_t t = 0; t < ext["textures"].size(); ++t) {
    const json& tex = ext["textures"][t];
    if (!tex.contains("progressive")) continue;
    if (const std::string problem = relative_uri_problem(tex["progressive"]["uri"].get<std::string>()); !problem.empty())
      sink.add(11, kExtensionPointer + "/textures/" + std::to_string(t) + "/progressive/uri", problem);
  }
}

}  // namespace

ValidationResult validate_bundle(const fs::path& file, const ValidationOptions& options) {
  return validate_bundle_bytes(read_file(file), file.string(), file.parent_path(), options);
}

ValidationResult validate_bundle_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name, const fs::path& folder,
                                       const ValidationOptions& options) {
  ValidationResult result;
  RuleSink sink(result);
  const GltfContainer doc = split_gltf_container(bytes, name);
  const json root = parse_gltf_json(doc.jsonText, name);
  ++result.filesChecked;
  if (!root.is_object()) {
    sink.add(1, "", "the glTF document must be a JSON object");
    return result;
  }
  const bool used = root.contains("extensionsUsed") && root["extensionsUsed"].is_array() &&
                    std::find(root["extensionsUsed"].begin(), root["extensionsUsed"].end(), json(kExtensionName)) != root["extensionsUsed"].end();
  if (!root.contains("extensions") || !root["extensions"].is_object() || !root["extensions"].contains(kExtensionName)) {
    sink.add(1, kExtensionPointer, "missing: this is not a TEXMESH_adaptive_streaming bundle");
    return result;
  }
  if (!used) sink.add(1, "/extensionsUsed", std::string("must list ") + kExtensionName);
  if (root.contains("extensionsRequired") && root["extensionsRequired"].is_array() &&
      std::find(root["extensionsRequired"].begin(), root["extensionsRequired"].end(), json(kExtensionName)) != root["extensionsRequired"].end())
    sink.add(1, "/extensionsRequired", std::string("must not list ") + kExtensionName + ": a loader without it shows the core");
  const json& ext = root["extensions"][kExtensionName];
  for (const SchemaViolation& v : check_schema(ext, "glTF.TEXMESH_adaptive_streaming.schema.json", kExtensionPointer)) sink.add(1, v.pointer, v.message);
  if (!result.violations.empty()) return result;  // the rules below assume the schema's types

  check_templates(ext, sink);
  const bool bounded = check_reader_bounds(root, ext, sink);
  if (!check_byte_ranges(root, doc, folder, sink) || !bounded || !result.violations.empty()) return result;

  tinygltf::Model model;
  StreamingExtension typed;
  try {
    model = load_gltf_bytes(bytes, folder.string(), nullptr, name);
    typed = read_extension(model);
  } catch (const UserError& e) {
    sink.add_reader_error(1, e.what(), "");
    return result;
  }
  check_level_rules(model, typed, sink);
  if (std::is_sorted(options.decodedBefore.begin(), options.decodedBefore.end())) {
    check_texture_rules(model, typed, folder, options, sink);
  } else {  // the tile checks look fingerprints up by binary search
    ValidationOptions sorted = options;
    std::sort(sorted.decodedBefore.begin(), sorted.decodedBefore.end());
    check_texture_rules(model, typed, folder, sorted, sink);
  }
  // Rule 12, level copies: every EXT_meshopt_compression copy decodes to its view's bytes.
  if (options.deep)
    for (std::size_t v = 0; v < model.bufferViews.size(); ++v)
      if (const std::string why = meshopt_copy_problem(model, v); !why.empty())
        sink.add(12, "/bufferViews/" + std::to_string(v) + "/extensions/EXT_meshopt_compression", why);
  return result;
}

}  // namespace texmesh
