#include "texmesh/gltf_file.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "texmesh/bundle_uri.h"
#include "texmesh/durable_write.h"
#include "texmesh/gltf_container.h"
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


// tinygltf refuses a primitive whose index accessor has no buffer view, which is exactly how
// KHR_draco_mesh_compression primitives are written. Such primitives lose their "indices" for the parse
// and get them back afterwards.
struct DracoIndices {
  std::size_t mesh, primitive;
  int accessor;
};

std::string hide_draco_indices(const std::string& json_text, std::vector<DracoIndices>& hidden, const std::string& file) {
  if (json_text.find("KHR_draco_mesh_compression") == std::string::npos) return json_text;
  nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("meshes") || !j["meshes"].is_array()) return json_text;  // tinygltf reports it
  for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
    auto& mesh = j["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      auto& prim = mesh["primitives"][p];
      if (!prim.is_object() || !prim.contains("indices") || !prim["indices"].is_number_integer()) continue;
      if (!prim.contains("extensions") || !prim["extensions"].is_object() || !prim["extensions"].contains("KHR_draco_mesh_compression")) continue;
      hidden.push_back({m, p, prim["indices"].get<int>()});
      prim.erase("indices");
    }
  }
  (void)file;
  return j.dump();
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

// tinygltf's file callbacks for a bundle on disk: every file it opens is confined to the bundle's folder.
// Whatever exists "exists", so that confined_read, not a bare "File not found", says what is wrong.
bool confined_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(path, ec));
}
std::string expand_nothing(const std::string& path, void*) { return path; }
bool confined_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* folder) {
  if (const std::string problem = confined_file_problem(*static_cast<const std::filesystem::path*>(folder), path); !problem.empty()) {
    if (err) *err += problem;  // tinygltf names the file
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) {
    if (err) *err += path + ": read failed\n";
    return false;
  }
  return true;
}
bool refuse_writes(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

}  // namespace

tinygltf::Model load_gltf_bytes(std::vector<std::uint8_t> bytes, const std::string& base_dir, const tinygltf::FsCallbacks* fs,
                                const std::string& name) {
  if (bytes.size() > 0xFFFFFFF0u) throw UserError(name + ": too large for a glTF file (" + std::to_string(bytes.size()) + " bytes)");
  // The container checked and the JSON's depth bounded before tinygltf (which recurses) sees either.
  GltfContainer container = split_gltf_container(bytes, name);
  check_json_depth(container.jsonText, name);
  const bool glb = container.glb;
  std::vector<DracoIndices> hidden;
  std::string text;
  if (glb) {
    const std::string shown = hide_draco_indices(container.jsonText, hidden, name);
    if (!hidden.empty()) bytes = glb_with_json(bytes, shown);
  } else {
    text = hide_draco_indices(container.jsonText, hidden, name);
  }
  tinygltf::TinyGLTF loader;
  if (fs) loader.SetFsCallbacks(*fs);
  loader.SetImageLoader(skip_image_decoding, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir)
                      : loader.LoadASCIIFromString(&model, &err, &warn, text.data(), static_cast<unsigned>(text.size()), base_dir);
  if (!ok) throw UserError(name + ": cannot read glTF: " + first_line(err.empty() ? warn : err));
  for (const DracoIndices& h : hidden)
    if (h.mesh < model.meshes.size() && h.primitive < model.meshes[h.mesh].primitives.size())
      model.meshes[h.mesh].primitives[h.primitive].indices = h.accessor;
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
  std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
  const tinygltf::FsCallbacks confined{confined_exists, expand_nothing, confined_read, refuse_writes, &folder};
  return load_gltf_bytes(std::move(bytes), folder.string(), &confined, path.string());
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
