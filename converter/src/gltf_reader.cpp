#include "texmesh/gltf_reader.h"

#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "gltf_compression.h"
#include "gltf_scene.h"
#include "mesh_builder.h"
#include "obj_parser.h"
#include "scan_paths.h"
#include "value_index.h"
#include "texmesh/accessor_data.h"
#include "texmesh/bundle_uri.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_container.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_header.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// Extensions a required list may name: the ones read here, and material ones whose absence changes only
// shading the bundle does not carry.
bool readable_required_extension(const std::string& name) {
  static const std::set<std::string> read{"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization",
                                          "KHR_texture_transform", "KHR_materials_unlit", "KHR_materials_emissive_strength",
                                          "EXT_mesh_gpu_instancing"};
  return read.count(name) > 0;
}

// KHR_texture_transform on a texture reference: uv' = T R S uv, and possibly another UV set.
struct UvTransform {
  double offset[2] = {0, 0}, rotation = 0, scale[2] = {1, 1};
  int texCoord = 0;
  bool any = false;
  bool same_as(const UvTransform& o) const {
    return texCoord == o.texCoord && offset[0] == o.offset[0] && offset[1] == o.offset[1] && rotation == o.rotation && scale[0] == o.scale[0] &&
           scale[1] == o.scale[1];
  }
  void apply(float& u, float& v) const {
    const double c = std::cos(rotation), s = std::sin(rotation);
    const double su = scale[0] * u, sv = scale[1] * v;
    u = float(offset[0] + c * su + s * sv);
    v = float(offset[1] - s * su + c * sv);
  }
};

UvTransform texture_transform(const tinygltf::TextureInfo& info) {
  UvTransform t;
  t.texCoord = info.texCoord;
  const auto it = info.extensions.find("KHR_texture_transform");
  if (it == info.extensions.end()) return t;
  const tinygltf::Value& e = it->second;
  auto pair = [&](const char* key, double* out) {
    if (!e.Has(key)) return;
    const tinygltf::Value& a = e.Get(key);
    if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
      throw UserError(std::string("KHR_texture_transform: ") + key + " is not two numbers");
    out[0] = a.Get(0).GetNumberAsDouble(), out[1] = a.Get(1).GetNumberAsDouble();
  };
  pair("offset", t.offset);
  pair("scale", t.scale);
  if (e.Has("rotation")) {
    if (!e.Get("rotation").IsNumber()) throw UserError("KHR_texture_transform: rotation is not a number");
    t.rotation = e.Get("rotation").GetNumberAsDouble();
  }
  if (e.Has("texCoord") && e.Get("texCoord").IsNumber()) t.texCoord = e.Get("texCoord").GetNumberAsInt();
  if (!std::isfinite(t.offset[0] + t.offset[1] + t.scale[0] + t.scale[1] + t.rotation)) throw UserError("KHR_texture_transform: a value is not finite");
  t.any = true;
  return t;
}

// One primitive's vertex data after decompression: accessors read, or a Draco stream decoded.
struct PrimitiveData {
  std::vector<float> positions, normals, texcoords, colors;
  int colorComponents = 0;
  std::vector<std::uint32_t> indices;  // as the primitive's mode orders them
  std::size_t vertices = 0;
};

class GltfReader {
 public:
  GltfReader(const fs::path& path, const ScanReadOptions& options, Progress& progress, const fs::path& scratch)
      : path_(fs::absolute(path)), options_(options), progress_(progress), scratch_(scratch) {
    root_ = fs::weakly_canonical(path_.parent_path());
  }

  Scan read() {
    progress_.begin("reading " + path_.filename().string(), 0);
    std::error_code ec;
    const auto size = fs::file_size(path_, ec);
    if (ec) throw InputError(path_.string(), 0, "cannot read: " + ec.message());
    if (size > options_.maxFileBytes)
      throw InputError(path_.string(), 0, "file is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(options_.maxFileBytes));
    try {
      std::vector<std::uint8_t> bytes = read_file_bytes(path_);
      keep_image_data_uris(bytes);
      model_ = load_gltf_bytes(std::move(bytes), path_.parent_path().string(), nullptr, path_.string());
    } catch (const UserError& e) {
      throw InputError(path_.string(), 0, strip_name(e.message()), e.remedy());
    }
    progress_.end();
    Scan scan;
    scan.name = file_safe_name(path_.stem().string(), "scan");
    try {
      check_extensions();
      progress_.begin("decoding", 0);
      decode_meshopt_views(model_);
      progress_.end();
      build(scan);
    } catch (const InputError&) {
      throw;
    } catch (const UserError& e) {
      throw InputError(path_.string(), 0, e.message(), e.remedy());
    }
    return scan;
  }

 private:
  static std::vector<std::uint8_t> read_file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (!in.eof() && in.fail()) throw UserError(p.string() + ": read failed");
    return bytes;
  }

  // tinygltf hands an image's data: URI to its image loader and keeps neither; the scan needs the bytes.
  void keep_image_data_uris(const std::vector<std::uint8_t>& bytes) {
    const nlohmann::json doc = parse_gltf_json(split_gltf_container(bytes, path_.string()).jsonText, path_.string());
    if (!doc.is_object() || !doc.contains("images") || !doc["images"].is_array()) return;
    for (std::size_t i = 0; i < doc["images"].size(); ++i) {
      const auto& image = doc["images"][i];
      if (image.is_object() && image.contains("uri") && image["uri"].is_string() && image["uri"].get<std::string>().rfind("data:", 0) == 0)
        image_data_uris_[i] = image["uri"].get<std::string>();
    }
  }

  // load_gltf's messages start with the path; InputError adds it again.
  std::string strip_name(const std::string& message) const {
    const std::string prefix = path_.string() + ": ";
    return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
  }

  void check_extensions() {
    const bool ours = model_.extensions.count(kExtensionName) ||
                      std::find(model_.extensionsUsed.begin(), model_.extensionsUsed.end(), kExtensionName) != model_.extensionsUsed.end();
    if (ours)
      throw UserError(std::string("is already a texmesh bundle (it carries ") + kExtensionName +
                      "); convert its source scan, or serve this bundle as it is");
    for (const std::string& e : model_.extensionsRequired)
      if (!readable_required_extension(e)) throw UserError("requires extension " + e + ", which texmesh cannot read");
  }

  // Instancing multiplies a mesh: the vertices the scene places are counted from the accessors before any
  // is read, so a small file naming one mesh a thousand times is refused, not expanded until memory ends.
  void check_scene_size(const std::vector<MeshInstance>& instances) const {
    constexpr std::uint64_t kMaxSceneVertices = std::uint64_t(1) << 27;
    std::uint64_t vertices = 0;
    for (const MeshInstance& instance : instances)
      for (const tinygltf::Primitive& p : model_.meshes[instance.mesh].primitives) {
        const auto position = p.attributes.find("POSITION");
        if (position != p.attributes.end() && position->second >= 0 && std::size_t(position->second) < model_.accessors.size())
          vertices += model_.accessors[std::size_t(position->second)].count;
      }
    if (vertices > kMaxSceneVertices)
      throw UserError("the default scene places " + std::to_string(vertices) + " vertices (meshes counted once per node that shows them); at most " +
                      std::to_string(kMaxSceneVertices) + " are converted");
  }

  void build(Scan& scan) {
    const std::vector<MeshInstance> instances = scene_mesh_instances(model_);
    check_scene_size(instances);
    ObjData soup;  // glTF triangles in the form of the OBJ statements they amount to: one mesh builder for both
    soup.materialNames.clear();
    std::map<int, std::uint32_t> soup_material;  // glTF material (-1 = default) -> soup material
    std::size_t primitives = 0, points_and_lines = 0, without_normals = 0, with_colors = 0;
    bool alpha_dropped = false;
    std::vector<float> points;  // xyz rgb per soup position
    ValueIndex<6> positions;
    ValueIndex<3> normals;
    ValueIndex<2> texcoords;
    progress_.begin("reading primitives", instances.size());
    for (std::size_t k = 0; k < instances.size(); ++k) {
      const MeshInstance& instance = instances[k];
      const tinygltf::Mesh& mesh = model_.meshes[instance.mesh];
      for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const tinygltf::Primitive& p = mesh.primitives[pi];
        const std::string where = "mesh " + std::to_string(instance.mesh) + " primitive " + std::to_string(pi);
        if (p.mode >= 0 && p.mode <= 3) {
          ++points_and_lines;
          continue;
        }
        if (p.mode != -1 && p.mode != 4 && p.mode != 5 && p.mode != 6) throw UserError(where + ": mode " + std::to_string(p.mode) + " is not a glTF mode");
        ++primitives;
        const int material = p.material;
        if (material >= int(model_.materials.size()) || material < -1) throw UserError(where + ": material " + std::to_string(material) + " does not exist");
        const UvTransform uv = uv_transform_of(material);
        PrimitiveData data;
        try {
          data = primitive_data(p, uv.texCoord);
        } catch (const UserError& e) {
          throw UserError(where + ": " + e.message(), e.remedy());
        }
        if (data.normals.empty()) ++without_normals;
        const auto [it, added] = soup_material.try_emplace(material, std::uint32_t(soup.materialNames.size()));
        if (added) {
          soup.materialNames.push_back("m" + std::to_string(material));
          soup.materialLines.push_back(0);
        }
        const double det = determinant3(instance.world);
        std::vector<ObjCorner> vertex(data.vertices);  // the soup's position, uv and normal of each vertex
        for (std::size_t v = 0; v < data.vertices; ++v) {
          const auto q = transform_point(instance.world, &data.positions[3 * v]);
          for (double c : q)
            if (!std::isfinite(c)) throw UserError(where + ": a position is not finite");
          float point[6] = {float(q[0]), float(q[1]), float(q[2]), 1.0f, 1.0f, 1.0f};  // xyz rgb: a position is both
          if (data.colorComponents) {
            const float* c = &data.colors[std::size_t(data.colorComponents) * v];
            std::copy(c, c + 3, point + 3);
            if (data.colorComponents == 4 && c[3] < 1.0f) alpha_dropped = true;
          }
          vertex[v].position = positions.find_or_add(point, points);
          if (!data.normals.empty()) {
            const auto n = transform_normal(instance.world, &data.normals[3 * v]);
            const float normal[3] = {float(n[0]), float(n[1]), float(n[2])};
            vertex[v].normal = normals.find_or_add(normal, soup.normals);
          }
          if (!data.texcoords.empty()) {
            float u = data.texcoords[2 * v], t = data.texcoords[2 * v + 1];
            if (uv.any) uv.apply(u, t);
            const float texcoord[2] = {u, 1.0f - t};  // OBJ's orientation: v up
            vertex[v].texcoord = texcoords.find_or_add(texcoord, soup.texcoords);
          }
        }
        if (points.size() / 6 >= kNoIndex || soup.corners.size() + 3 * data.indices.size() >= kNoIndex)
          throw UserError("the scene has more vertices or corners than a bundle holds (2^32)");
        if (data.colorComponents) ++with_colors;
        add_faces(soup, data.indices, vertex, p.mode == -1 ? 4 : p.mode, it->second, det < 0);
      }
      progress_.advance(k + 1);
    }
    progress_.end();
    for (std::size_t i = 0; i < points.size(); i += 6) {
      soup.positions.insert(soup.positions.end(), points.begin() + std::ptrdiff_t(i), points.begin() + std::ptrdiff_t(i + 3));
      if (with_colors) soup.colors.insert(soup.colors.end(), points.begin() + std::ptrdiff_t(i + 3), points.begin() + std::ptrdiff_t(i + 6));
    }
    if (soup.faces.empty())
      throw UserError("no triangles to convert in the default scene (" + std::to_string(primitives) + " triangle primitive(s), " +
                      std::to_string(points_and_lines) + " point or line primitive(s); points and lines are not supported)");

    std::vector<std::uint32_t> material_of(soup.materialNames.size());
    for (const auto& [gltf_material, soup_index] : soup_material) {
      material_of[soup_index] = soup_index;
      scan.materials.resize(std::max<std::size_t>(scan.materials.size(), soup_index + 1));
      scan.materials[soup_index] = material(gltf_material, scan);
    }
    MeshBuildOptions build;
    if (scan.textures.empty() && !scan.mapImages.empty()) {  // UVs without a base colour texture are not kept
      progress_.notice(path_.string() + ": material maps are left out: no material has a base colour texture, so the bundle keeps no texture coordinates");
      scan.mapImages.clear();
      for (Material& m : scan.materials) m.normalTexture = m.occlusionTexture = m.metallicRoughnessTexture = m.emissiveTexture = -1;
    }
    build.keepTexcoords = !scan.textures.empty();
    MeshBuildStats stats;
    scan.mesh = build_triangle_mesh(soup, material_of, build, progress_, stats);
    if (scan.mesh.triangleCount() == 0) throw UserError("every triangle is degenerate (repeats a vertex); nothing to convert");

    const std::string name = path_.string() + ": ";
    if (stats.degenerateTrianglesDropped)
      progress_.notice(name + "dropped " + std::to_string(stats.degenerateTrianglesDropped) + " degenerate triangle(s) that repeat a vertex");
    if (points_and_lines) progress_.notice(name + "ignored " + std::to_string(points_and_lines) + " point or line primitive(s); only triangles are converted");
    if (without_normals) progress_.notice(name + std::to_string(without_normals) + " primitive(s) have no normals; computed smooth ones (a glTF viewer would shade them flat)");
    if (with_colors && with_colors != primitives) progress_.notice(name + "some primitives have vertex colours and others not; those without are white");
    if (alpha_dropped) progress_.notice(name + "vertex colour alpha is not carried into the bundle (RGB kept)");
    for (const auto& [kind, why] : left_out_maps_) progress_.notice(name + kind + " maps are left out (their factors are kept): " + why);
  }

  UvTransform uv_transform_of(int material) const {
    if (material < 0) return {};
    return texture_transform(model_.materials[std::size_t(material)].pbrMetallicRoughness.baseColorTexture);
  }

  static void add_faces(ObjData& soup, const std::vector<std::uint32_t>& idx, const std::vector<ObjCorner>& vertex, int mode,
                        std::uint32_t material, bool mirrored) {
    auto corner = [&](std::uint32_t v) { soup.corners.push_back(vertex[v]); };
    auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      ObjFace f;
      f.firstCorner = std::uint32_t(soup.corners.size());
      f.cornerCount = 3;
      f.material = material;
      f.smoothing = 1;  // normals a primitive lacks are computed smooth: a scan is a surface, not facets
      if (mirrored) std::swap(b, c);  // a mirroring transform turns the winding
      corner(a), corner(b), corner(c);
      soup.faces.push_back(f);
    };
    if (mode == 4)
      for (std::size_t i = 0; i + 2 < idx.size(); i += 3) triangle(idx[i], idx[i + 1], idx[i + 2]);
    else if (mode == 5)  // strip: every other triangle swaps its first two corners to keep the winding
      for (std::size_t i = 0; i + 2 < idx.size(); ++i) i % 2 ? triangle(idx[i + 1], idx[i], idx[i + 2]) : triangle(idx[i], idx[i + 1], idx[i + 2]);
    else
      for (std::size_t i = 1; i + 1 < idx.size(); ++i) triangle(idx[0], idx[i], idx[i + 1]);
  }

  PrimitiveData primitive_data(const tinygltf::Primitive& p, int texcoord_set) const {
    PrimitiveData d;
    const std::string uv_name = "TEXCOORD_" + std::to_string(texcoord_set);
    if (p.extensions.count("KHR_draco_mesh_compression")) {
      DecodedPrimitive draco = decode_draco_primitive(model_, p);
      auto take = [&](const std::string& key, int components, std::vector<float>& out) -> int {
        const auto it = draco.attributes.find(key);
        if (it == draco.attributes.end()) return 0;
        const int have = draco.components[key];
        if (have != components && !(key == "COLOR_0" && (have == 3 || have == 4)))
          throw UserError("KHR_draco_mesh_compression: " + key + " has " + std::to_string(have) + " components");
        out = std::move(it->second);
        return have;
      };
      if (!take("POSITION", 3, d.positions)) throw UserError("KHR_draco_mesh_compression: no POSITION attribute");
      take("NORMAL", 3, d.normals);
      take(uv_name, 2, d.texcoords);
      d.colorComponents = take("COLOR_0", 4, d.colors);
      d.vertices = draco.points;
      d.indices = std::move(draco.indices);
      if (p.mode != -1 && p.mode != 4) throw UserError("KHR_draco_mesh_compression holds triangles, but the primitive's mode is " + std::to_string(p.mode));
    } else {
      auto attribute = [&](const std::string& key, std::vector<float>& out) -> int {
        const auto it = p.attributes.find(key);
        if (it == p.attributes.end()) return 0;
        out = read_accessor_values(model_, it->second);
        return tinygltf::GetNumComponentsInType(std::uint32_t(model_.accessors[std::size_t(it->second)].type));
      };
      if (attribute("POSITION", d.positions) != 3) throw UserError("no VEC3 POSITION attribute");
      d.vertices = d.positions.size() / 3;
      auto check = [&](const std::string& key, int components, int want, const std::vector<float>& values) {
        if (components && (components != want || values.size() != d.vertices * std::size_t(want)))
          throw UserError(key + " does not hold one " + std::to_string(want) + "-component value per vertex");
      };
      check("NORMAL", attribute("NORMAL", d.normals), 3, d.normals);
      check(uv_name, attribute(uv_name, d.texcoords), 2, d.texcoords);
      d.colorComponents = attribute("COLOR_0", d.colors);
      if (d.colorComponents) {
        if (d.colorComponents != 3 && d.colorComponents != 4) throw UserError("COLOR_0 is neither VEC3 nor VEC4");
        check("COLOR_0", d.colorComponents, d.colorComponents, d.colors);
      }
      if (p.indices >= 0) d.indices = read_index_accessor(model_, p.indices);
      else
        for (std::size_t v = 0; v < d.vertices; ++v) d.indices.push_back(std::uint32_t(v));
    }
    for (std::uint32_t i : d.indices)
      if (i >= d.vertices) throw UserError("index " + std::to_string(i) + " is past its " + std::to_string(d.vertices) + " vertices");
    for (float v : d.texcoords)
      if (!std::isfinite(v)) throw UserError(uv_name + " holds a value that is not finite");
    return d;
  }

  Material material(int index, Scan& scan) {
    Material out;
    if (index < 0) {
      out.name = "default";  // glTF's default material: white, untextured, metallic 1 and roughness 1
      out.metallicFactor = 1.0f;
      return out;
    }
    const tinygltf::Material& m = model_.materials[std::size_t(index)];
    out.name = m.name.empty() ? "material_" + std::to_string(index) : m.name;
    const auto& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) out.baseColorFactor = {float(f[0]), float(f[1]), float(f[2]), float(f[3])};
    const auto& e = m.emissiveFactor;
    if (e.size() == 3) out.emissiveFactor = {float(e[0]), float(e[1]), float(e[2])};
    out.metallicFactor = float(m.pbrMetallicRoughness.metallicFactor);
    out.roughnessFactor = float(m.pbrMetallicRoughness.roughnessFactor);
    for (float v : {out.baseColorFactor[0], out.baseColorFactor[1], out.baseColorFactor[2], out.baseColorFactor[3], out.metallicFactor, out.roughnessFactor,
                    out.emissiveFactor[0], out.emissiveFactor[1], out.emissiveFactor[2]})
      if (!(v >= 0.0f && v <= 1.0f)) throw UserError("material '" + out.name + "' has a factor outside 0..1");
    const int texture = m.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0) out.baseColorTexture = texture_index(texture, out.name, scan);
    // The other maps ride on the base colour's texture coordinates, the only ones the bundle keeps.
    const UvTransform uv = uv_transform_of(index);
    auto map = [&](const tinygltf::TextureInfo& info, int& slot, const char* kind) {
      if (info.index < 0) return;
      slot = map_image(info, uv, kind, out.name, scan);
    };
    map(m.pbrMetallicRoughness.metallicRoughnessTexture, out.metallicRoughnessTexture, "metallic-roughness");
    map(m.emissiveTexture, out.emissiveTexture, "emissive");
    if (m.normalTexture.index >= 0) {
      out.normalTexture = map_image(as_texture_info(m.normalTexture), uv, "normal", out.name, scan);
      out.normalScale = float(m.normalTexture.scale);
      if (!std::isfinite(out.normalScale)) throw UserError("material '" + out.name + "': normalTexture.scale is not finite");
    }
    if (m.occlusionTexture.index >= 0) {
      out.occlusionTexture = map_image(as_texture_info(m.occlusionTexture), uv, "occlusion", out.name, scan);
      out.occlusionStrength = float(m.occlusionTexture.strength);
      if (!(out.occlusionStrength >= 0.0f && out.occlusionStrength <= 1.0f)) throw UserError("material '" + out.name + "': occlusionTexture.strength is outside 0..1");
    }
    return out;
  }

  template <typename Info>
  static tinygltf::TextureInfo as_texture_info(const Info& info) {
    tinygltf::TextureInfo t;
    t.index = info.index;
    t.texCoord = info.texCoord;
    t.extensions = info.extensions;
    return t;
  }

  // A map is carried when the bundle's UVs fit it (the base colour's set and transform) and its image
  // reads; otherwise it is left out with a notice, never an error: the base colour is what a scan is.
  int map_image(const tinygltf::TextureInfo& info, const UvTransform& base_uv, const std::string& kind, const std::string& material, Scan& scan) {
    if (std::size_t(info.index) >= model_.textures.size()) throw UserError("material '" + material + "' names texture " + std::to_string(info.index) + ", which does not exist");
    if (!texture_transform(info).same_as(base_uv)) return left_out(kind, "its texture coordinates differ from the base colour's");
    const int image = model_.textures[std::size_t(info.index)].source;
    if (image < 0 || std::size_t(image) >= model_.images.size()) return left_out(kind, "its image is not one texmesh reads");
    if (const auto known = map_ids_.find(image); known != map_ids_.end()) return known->second;
    int id = -1;
    try {
      const fs::path file = image_file(std::size_t(image));
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) throw InputError(path_.string(), 0, "image '" + file.string() + "' not found");
      scan.mapImages.push_back(probe_image(file, path_.string(), 0, options_.imageLimits));
      id = int(scan.mapImages.size() - 1);
    } catch (const InputError& e) {
      progress_.notice(e.message() + "; the " + kind + " map of material '" + material + "' is left out");
    }
    map_ids_[image] = id;
    return id;
  }

  int left_out(const std::string& kind, const std::string& why) {
    left_out_maps_[kind] = why;
    return -1;
  }

  int texture_index(int texture, const std::string& material, Scan& scan) {
    if (std::size_t(texture) >= model_.textures.size()) throw UserError("material '" + material + "' names texture " + std::to_string(texture) + ", which does not exist");
    const int image = model_.textures[std::size_t(texture)].source;
    if (image < 0 || std::size_t(image) >= model_.images.size())
      return flat("texture " + std::to_string(texture) + " has no image texmesh can read (KTX2 and WebP sources are not read)", material);
    const auto known = image_ids_.find(image);
    if (known != image_ids_.end()) return known->second;
    int id = -1;
    try {
      const fs::path file = image_file(std::size_t(image));
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) return flat("image " + std::to_string(image) + " ('" + file.string() + "') not found", material);
      scan.textures.push_back(probe_image(file, path_.string(), 0, options_.imageLimits));
      id = int(scan.textures.size() - 1);
    } catch (const InputError& e) {
      if (!options_.allowMissingTexture) throw;
      progress_.notice(e.message() + "; material '" + material + "' becomes flat");
    }
    image_ids_[image] = id;
    return id;
  }

  int flat(const std::string& problem, const std::string& material) {
    if (!options_.allowMissingTexture) throw UserError(problem, Remedy{"read.allowMissingTexture", "to use a flat material"});
    progress_.notice(path_.string() + ": " + problem + "; material '" + material + "' becomes flat");
    return -1;
  }

  // The image as a file: its own file for a uri, else its bytes written to the scratch folder.
  fs::path image_file(std::size_t index) {
    const tinygltf::Image& image = model_.images[index];
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
      return resolve_scan_reference(uri_path(image.uri), path_.parent_path(), root_, options_.allowOutsidePaths, path_.string(), 0, "image");
    }
    std::vector<std::uint8_t> bytes;
    if (const auto data_uri = image_data_uris_.find(index); data_uri != image_data_uris_.end()) {
      std::string mime;
      std::vector<unsigned char> decoded;
      if (!tinygltf::DecodeDataURI(&decoded, mime, data_uri->second, 0, false) || decoded.empty())
        throw InputError(path_.string(), 0, "image " + std::to_string(index) + ": its data: URI does not decode");
      bytes.assign(decoded.begin(), decoded.end());
    } else if (image.bufferView >= 0) {
      const auto view = buffer_view_bytes(model_, image.bufferView);
      bytes.assign(view.begin(), view.end());
    } else {
      throw InputError(path_.string(), 0, "image " + std::to_string(index) + " has neither a uri nor a buffer view");
    }
    const auto header = read_image_header(bytes);
    const std::string extension = header ? (header->mimeType == "image/png" ? ".png" : ".jpg") : ".img";
    fs::create_directories(scratch_);
    std::string stem = file_safe_name(image.name.empty() ? scan_stem() + "_image" + std::to_string(index) : image.name, "image");
    if (!scratch_names_.insert(stem).second) stem += "_" + std::to_string(index);  // two images of one name
    scratch_names_.insert(stem);
    const fs::path file = scratch_ / (stem + extension);
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out.flush()) throw UserError(file.string() + ": cannot write an embedded image");
    return file;
  }

  std::string scan_stem() const { return file_safe_name(path_.stem().string(), "scan"); }

  fs::path path_;
  fs::path root_;
  const ScanReadOptions& options_;
  Progress& progress_;
  fs::path scratch_;
  tinygltf::Model model_;
  std::map<int, int> image_ids_;
  std::map<std::size_t, std::string> image_data_uris_;
  std::map<int, int> map_ids_;  // glTF image -> Scan::mapImages
  std::map<std::string, std::string> left_out_maps_;  // kind -> why
  std::set<std::string> scratch_names_;
};

}  // namespace

Scan read_gltf(const fs::path& path, const ScanReadOptions& options, Progress& progress, const fs::path& scratch) {
  return GltfReader(path, options, progress, scratch).read();
}

}  // namespace texmesh
