#include "texmesh/gltf_file.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "texmesh/bundle_uri.h"
#include "texmesh/durable_write.h"
#include "texmesh/gltf_container.h"
#include "texmesh/reader_limits.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// Keeps the image's bytes reference but decodes nothing.
bool skip_image_decoding(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::string first_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}


// Two things glTF allows that tinygltf 2.7 refuses, hidden from its parse and put back afterwards:
// - a primitive whose index accessor has no buffer view, which is exactly how KHR_draco_mesh_compression
//   primitives are written: its "indices" are removed for the parse;
// - a buffer with no uri that only stands in for EXT_meshopt_compression data ("fallback": true, as
//   gltfpack -c writes): it gets a 3-byte data URI for the parse and comes back with no bytes, for a
//   reader that decodes the compressed views to fill (buffer_view_bytes refuses it until then).
struct TinygltfWorkarounds {
  struct DracoIndices {
    std::size_t mesh, primitive;
    int accessor;
  };
  std::vector<DracoIndices> dracoIndices;
  std::vector<std::size_t> fallbackBuffers;
  bool any() const { return !dracoIndices.empty() || !fallbackBuffers.empty(); }
};

bool is_fallback_only(const nlohmann::json& buffer) {
  if (!buffer.is_object() || buffer.contains("uri") || !buffer.contains("extensions") || !buffer["extensions"].is_object()) return false;
  const auto ext = buffer["extensions"].find("EXT_meshopt_compression");
  if (ext == buffer["extensions"].end() || !ext->is_object()) return false;
  const auto fallback = ext->find("fallback");
  return fallback != ext->end() && fallback->is_boolean() && fallback->get<bool>();
}

// In a GLB, the first buffer without a uri is the BIN chunk, whatever it is marked.
TinygltfWorkarounds work_around_tinygltf(nlohmann::json& j, bool glb) {
  TinygltfWorkarounds w;
  if (!j.is_object()) return w;  // tinygltf reports it
  if (j.contains("buffers") && j["buffers"].is_array())
    for (std::size_t b = 0; b < j["buffers"].size(); ++b) {
      if (!is_fallback_only(j["buffers"][b]) || (glb && b == 0)) continue;
      w.fallbackBuffers.push_back(b);
      j["buffers"][b]["uri"] = "data:application/octet-stream;base64,AAAA";
      j["buffers"][b]["byteLength"] = 3;
    }
  if (!j.contains("meshes") || !j["meshes"].is_array()) return w;
  for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
    auto& mesh = j["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      auto& prim = mesh["primitives"][p];
      if (!prim.is_object() || !prim.contains("indices") || !prim["indices"].is_number_integer()) continue;
      if (!prim.contains("extensions") || !prim["extensions"].is_object() || !prim["extensions"].contains("KHR_draco_mesh_compression")) continue;
      w.dracoIndices.push_back({m, p, prim["indices"].get<int>()});
      prim.erase("indices");
    }
  }
  return w;
}

void undo_workarounds(const TinygltfWorkarounds& w, tinygltf::Model& model) {
  for (const auto& h : w.dracoIndices)
    if (h.mesh < model.meshes.size() && h.primitive < model.meshes[h.mesh].primitives.size())
      model.meshes[h.mesh].primitives[h.primitive].indices = h.accessor;
  for (std::size_t b : w.fallbackBuffers)
    if (b < model.buffers.size()) {
      model.buffers[b].data.clear();
      model.buffers[b].uri.clear();
    }
}

std::vector<std::uint8_t> glb_with_json(const std::vector<std::uint8_t>& glb, const std::string& json) {
  // GLB: 12-byte header, then chunks (length, type, data padded to 4). Only the first (JSON) changes.
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const std::size_t rest = 20 + std::size_t(json_length);
  std::string padded = json;
  while (padded.size() % 4) padded.push_back(' ');
  std::vector<std::uint8_t> out(glb.begin(), glb.begin() + 12);
  const auto jl = static_cast<std::uint32_t>(padded.size());
  const std::uint32_t json_type = 0x4E4F534A;
  out.insert(out.end(), reinterpret_cast<const std::uint8_t*>(&jl), reinterpret_cast<const std::uint8_t*>(&jl) + 4);
  out.insert(out.end(), reinterpret_cast<const std::uint8_t*>(&json_type), reinterpret_cast<const std::uint8_t*>(&json_type) + 4);
  out.insert(out.end(), padded.begin(), padded.end());
  if (rest < glb.size()) out.insert(out.end(), glb.begin() + std::ptrdiff_t(rest), glb.end());
  const auto total = static_cast<std::uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  return out;
}

// tinygltf's file callbacks for a bundle on disk: every file it opens is confined to the bundle's folder,
// a buffer's file is read only as far as its byteLength declares (checked before reading: a 5 GB file
// behind a 100-byte buffer is never loaded), and all files read together stay within kMaxBufferBytes.
struct ConfinedReads {
  std::filesystem::path folder;
  std::map<std::filesystem::path, std::uint64_t> declared;  // buffer file -> byteLength
  std::uint64_t budget = kMaxBufferBytes;
};

ConfinedReads confined_reads(const std::filesystem::path& folder, const nlohmann::json& doc) {
  ConfinedReads reads{folder, {}, kMaxBufferBytes};
  if (!doc.contains("buffers") || !doc["buffers"].is_array()) return reads;
  for (const auto& b : doc["buffers"])
    if (b.is_object() && b.contains("uri") && b["uri"].is_string() && b.contains("byteLength") && b["byteLength"].is_number_unsigned() &&
        b["uri"].get<std::string>().rfind("data:", 0) != 0)
      reads.declared[(folder / uri_path(b["uri"].get<std::string>())).lexically_normal()] = b["byteLength"].get<std::uint64_t>();
  return reads;
}

// Whatever exists "exists", so that confined_read, not a bare "File not found", says what is wrong.
bool confined_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(path, ec));
}
std::string expand_nothing(const std::string& path, void*) { return path; }
bool confined_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* context) {
  ConfinedReads& reads = *static_cast<ConfinedReads*>(context);
  auto refuse = [&](const std::string& why) {
    if (err) *err += why;  // tinygltf names the file
    return false;
  };
  if (const std::string problem = confined_file_problem(reads.folder, path); !problem.empty()) return refuse(problem);
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return refuse(path + ": " + ec.message());
  // A buffer's file may run past its byteLength (glTF allows it): only the declared bytes are read.
  std::uint64_t wanted = size;
  if (const auto declared = reads.declared.find(std::filesystem::absolute(path).lexically_normal()); declared != reads.declared.end()) {
    if (size < declared->second) return refuse(path + ": " + std::to_string(size) + " bytes, but its buffer declares " + std::to_string(declared->second));
    wanted = declared->second;
  }
  if (wanted > reads.budget) return refuse(path + ": " + std::to_string(wanted) + " bytes, more than a reader holds (" + std::to_string(kMaxBufferBytes >> 30) + " GiB in all)");
  reads.budget -= wanted;
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(wanted));
  if (!in.read(reinterpret_cast<char*>(out->data()), std::streamsize(wanted))) return refuse(path + ": read failed\n");
  return true;
}
bool refuse_writes(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

}  // namespace

tinygltf::Model load_gltf_bytes(std::vector<std::uint8_t> bytes, const std::string& base_dir, const tinygltf::FsCallbacks* fs,
                                const std::string& name) {
  if (bytes.size() > 0xFFFFFFF0u) throw UserError(name + ": too large for a glTF file (" + std::to_string(bytes.size()) + " bytes)");
  // The container checked, the JSON's depth bounded and its declared buffers held to the budget before
  // tinygltf (which recurses, and allocates what buffers declare) sees any of it.
  GltfContainer container = split_gltf_container(bytes, name);
  nlohmann::json doc = parse_gltf_json(container.jsonText, name);
  check_declared_buffer_bytes(doc, name);
  ConfinedReads reads;  // for a bundle on disk, when the caller brings no file callbacks of its own
  if (!fs) reads = confined_reads(std::filesystem::absolute(base_dir.empty() ? "." : base_dir), doc);
  const tinygltf::FsCallbacks confined{confined_exists, expand_nothing, confined_read, refuse_writes, &reads};
  const bool glb = container.glb;
  const TinygltfWorkarounds workarounds = work_around_tinygltf(doc, glb);
  std::string text;
  if (workarounds.any()) {
    if (glb) bytes = glb_with_json(bytes, doc.dump());
    else text = doc.dump();
  } else if (!glb) {
    text = std::move(container.jsonText);
  }
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(fs ? *fs : confined);
  loader.SetImageLoader(skip_image_decoding, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir)
                      : loader.LoadASCIIFromString(&model, &err, &warn, text.data(), static_cast<unsigned>(text.size()), base_dir);
  if (!ok) throw UserError(name + ": cannot read glTF: " + first_line(err.empty() ? warn : err));
  undo_workarounds(workarounds, model);
  return model;
}

tinygltf::Model load_gltf(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw UserError(path.string() + ": file not found");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > 0xFFFFFFF0u) throw UserError(path.string() + ": too large for a glTF file (" + std::to_string(size) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) throw UserError(path.string() + ": read failed");
  // External buffers are read only inside the file's folder (links resolved, regular files only).
  return load_gltf_bytes(std::move(bytes), std::filesystem::absolute(path).parent_path().string(), nullptr, path.string());
}

namespace {

nlohmann::json to_json(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::BOOL_TYPE: return v.Get<bool>();
    case tinygltf::INT_TYPE: return v.Get<int>();
    case tinygltf::REAL_TYPE: return v.Get<double>();
    case tinygltf::STRING_TYPE: return v.Get<std::string>();
    case tinygltf::ARRAY_TYPE: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& e : v.Get<tinygltf::Value::Array>()) a.push_back(to_json(e));
      return a;
    }
    case tinygltf::OBJECT_TYPE: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& [k, e] : v.Get<tinygltf::Value::Object>()) o[k] = to_json(e);
      return o;
    }
    default: return nullptr;
  }
}

bool is_external(const tinygltf::Buffer& b) { return !b.uri.empty() && b.uri.rfind("data:", 0) != 0; }

// The main file's bytes, serialised in memory: the JSON (and a GLB's BIN chunk) of `model` with its
// external buffers named by their uri and length, and the buffer views' extensions, which tinygltf 2.7
// does not write (EXT_meshopt_compression lives there).
std::vector<std::uint8_t> main_file_bytes(const tinygltf::Model& model, bool glb, const std::string& name) {
  // A copy without the external buffers' bytes: tinygltf's stream writer would inline them as data URIs.
  tinygltf::Model shell = model;
  for (tinygltf::Buffer& b : shell.buffers)
    if (is_external(b)) b.data.clear();
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(nullptr, nullptr);  // images are files already placed, or views of a buffer
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&shell, out, !glb, glb)) throw UserError(name + ": cannot serialise glTF");
  const std::string serialised = out.str();
  std::vector<std::uint8_t> bytes(serialised.begin(), serialised.end());
  nlohmann::json j = parse_gltf_json(split_gltf_container(bytes, name).jsonText, name);
  for (std::size_t i = 0; i < model.buffers.size(); ++i) {
    if (!is_external(model.buffers[i])) continue;
    j["buffers"][i]["uri"] = model.buffers[i].uri;
    j["buffers"][i]["byteLength"] = model.buffers[i].data.size();
  }
  for (std::size_t i = 0; i < model.bufferViews.size(); ++i)
    for (const auto& [ext, value] : model.bufferViews[i].extensions) j["bufferViews"][i]["extensions"][ext] = to_json(value);
  if (glb) return glb_with_json(bytes, j.dump());
  const std::string text = j.dump(2);
  return {text.begin(), text.end()};
}

}  // namespace

void save_gltf(const tinygltf::Model& model, const std::filesystem::path& path, bool glb) {
  // Every file written once, every write checked and synced: a full disk is an error, never a short file
  // reported as written (tinygltf's file writer checks none of its writes).
  for (const tinygltf::Buffer& b : model.buffers)
    if (is_external(b)) write_file_durably(path.parent_path() / uri_path(b.uri), b.data);
  write_file_durably(path, main_file_bytes(model, glb, path.string()));
}

}  // namespace texmesh
