#include "texmesh/obj_reader.h"

#include <map>
#include <set>
#include <sstream>

#include "mesh_builder.h"
#include "mtl_parser.h"
#include "obj_parser.h"
#include "scan_paths.h"
#include "text_decoding.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

class ObjReader {
 public:
  ObjReader(const fs::path& obj, const ScanReadOptions& options, Progress& progress)
      : obj_(fs::absolute(obj)), options_(options), progress_(progress) {
    root_ = fs::weakly_canonical(obj_.parent_path());
  }

  Scan read() {
    progress_.begin("reading " + obj_.filename().string(), 0);
    const DecodedText decoded = decode_text(read_file_bytes(obj_.string(), options_.maxFileBytes), obj_.string());
    progress_.end();
    if (decoded.encoding == "Latin-1") progress_.notice(obj_.string() + ": not valid UTF-8; read as Latin-1");
    const std::string& text = decoded.text;
    progress_.begin("parsing", text.size());
    ObjData data = parse_obj(text, obj_.string(), {}, [this](std::size_t done) { progress_.advance(done); });
    progress_.end();
    for (const auto& n : data.notices) progress_.notice(obj_.string() + ": " + n);
    check_has_faces(data);

    load_libraries(data);
    Scan scan;
    scan.name = file_safe_name(obj_.stem().string(), "scan");
    const std::vector<std::uint32_t> material_of = resolve_materials(data, scan);

    MeshBuildOptions build;
    build.keepTexcoords = !scan.textures.empty();
    MeshBuildStats stats;
    scan.mesh = build_triangle_mesh(data, material_of, build, progress_, stats);
    if (scan.mesh.triangleCount() == 0)
      throw InputError(obj_.string(), 0, "every face is degenerate (repeats a vertex); nothing to convert");
    if (stats.degenerateTrianglesDropped)
      progress_.notice(obj_.string() + ": dropped " + std::to_string(stats.degenerateTrianglesDropped) +
                       " degenerate triangle(s) that repeat a vertex");
    if (stats.polygonsWithRepeatedCorners)
      progress_.notice(obj_.string() + ": " + std::to_string(stats.polygonsWithRepeatedCorners) +
                       " polygon(s) visit a vertex twice; repeated corners were dropped");
    if (data.normals.empty()) progress_.notice(obj_.string() + ": the file has no normals; computed smooth normals per smoothing group");
    if (data.pointElements || data.lineElements)
      progress_.notice(obj_.string() + ": ignored " + std::to_string(data.pointElements) + " point and " +
                       std::to_string(data.lineElements) + " line element(s); only faces are converted");
    return scan;
  }

 private:
  void check_has_faces(const ObjData& data) const {
    if (!data.faces.empty()) return;
    std::ostringstream why;
    why << "no faces to convert (" << data.positions.size() / 3 << " vertices";
    if (data.pointElements) why << ", " << data.pointElements << " point elements";
    if (data.lineElements) why << ", " << data.lineElements << " line elements";
    why << "; points and lines are not supported)";
    throw InputError(obj_.string(), 0, why.str());
  }

  // Resolves `name` as written in `referrer` against `base`; enforces the input-folder rule.
  fs::path resolve(const std::string& name, const fs::path& base, const std::string& referrer, std::uint64_t line,
                   const char* what) const {
    return resolve_scan_reference(name, base, root_, options_.allowOutsidePaths, referrer, line, what);
  }

  // `mtllib` may list several files, or one file whose name has spaces: the whole rest of the line wins
  // when such a file exists.
  std::vector<std::string> library_names(const std::string& rest) const {
    std::error_code ec;
    if (fs::exists(obj_.parent_path() / rest, ec)) return {rest};
    std::vector<std::string> names;
    std::istringstream in(rest);
    for (std::string n; in >> n;) names.push_back(n);
    return names;
  }

  void load_libraries(const ObjData& data) {
    for (const ObjLibraryRef& ref : data.libraries) {
      for (std::string name : library_names(ref.name)) {
        for (char& c : name)
          if (c == '\\') c = '/';
        const fs::path path = resolve(name, obj_.parent_path(), obj_.string(), ref.line, "material library");
        // A library named again adds nothing (the first definition of a material wins): read it once.
        if (!loaded_libraries_.insert(path).second) continue;
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) {
          if (!options_.allowMissingTexture)
            throw InputError(obj_.string(), ref.line, "material library '" + name + "' not found",
                             Remedy{"read.allowMissingTexture", "to use flat materials"});
          progress_.notice(obj_.string() + ":" + std::to_string(ref.line) + ": material library '" + name +
                           "' not found; its materials become flat grey");
          continue;
        }
        progress_.begin("reading " + path.filename().string(), 0);
        const DecodedText decoded = decode_text(read_file_bytes(path.string(), 64ull << 20), path.string());
        if (decoded.encoding == "Latin-1") progress_.notice(path.string() + ": not valid UTF-8; read as Latin-1");
        progress_.begin("parsing " + path.filename().string(), decoded.text.size());
        MtlLibrary lib = parse_mtl(decoded.text, path.string(), [this](std::size_t done) { progress_.advance(done); });
        progress_.end();
        for (const auto& n : lib.notices) progress_.notice(n);
        for (MtlMaterial& m : lib.materials) {
          std::string name_key = m.name;  // copied: the value below moves from m
          materials_.try_emplace(std::move(name_key), LoadedMaterial{std::move(m), path});
        }
      }
    }
  }

  int texture_index(const MtlMaterial& m, const fs::path& mtl_path, Scan& scan) {
    const fs::path path = resolve(m.diffuseMap, mtl_path.parent_path(), mtl_path.string(), m.diffuseMapLine, "texture");
    const auto known = texture_ids_.find(path);
    if (known != texture_ids_.end()) return known->second;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      if (!options_.allowMissingTexture)
        throw InputError(mtl_path.string(), m.diffuseMapLine,
                         "texture '" + m.diffuseMap + "' not found", Remedy{"read.allowMissingTexture", "to use a flat material"});
      progress_.notice(mtl_path.string() + ":" + std::to_string(m.diffuseMapLine) + ": texture '" + m.diffuseMap +
                       "' not found; material '" + m.name + "' becomes flat");
      return -1;
    }
    TextureImage image;
    try {
      image = probe_image(path, mtl_path.string(), m.diffuseMapLine, options_.imageLimits);
    } catch (const InputError& e) {
      if (!options_.allowMissingTexture) throw;
      progress_.notice(e.message() + "; material '" + m.name + "' becomes flat");
      return -1;
    }
    scan.textures.push_back(image);
    const int id = static_cast<int>(scan.textures.size() - 1);
    texture_ids_[path] = id;
    return id;
  }

  // Output materials are the OBJ materials that faces use, in order of first use.
  std::vector<std::uint32_t> resolve_materials(const ObjData& data, Scan& scan) {
    std::vector<bool> used(data.materialNames.size(), false);
    for (const ObjFace& f : data.faces) used[f.material] = true;
    std::vector<std::uint32_t> material_of(data.materialNames.size(), 0);
    for (std::size_t i = 0; i < data.materialNames.size(); ++i) {
      if (!used[i]) continue;
      material_of[i] = static_cast<std::uint32_t>(scan.materials.size());
      Material out;
      const std::string& name = data.materialNames[i];
      out.name = (i == 0 && name.empty()) ? "default" : name;
      const auto found = materials_.find(name);
      if (found == materials_.end()) {
        if (i != 0 && !data.libraries.empty())
          progress_.notice(obj_.string() + ":" + std::to_string(data.materialLines[i]) + ": material '" + name +
                           "' is not defined in any material library; it becomes flat grey");
        out.baseColorFactor = {0.8f, 0.8f, 0.8f, 1.0f};
      } else {
        const MtlMaterial& m = found->second.material;
        if (!m.diffuseMap.empty()) out.baseColorTexture = texture_index(m, found->second.library, scan);
        // glTF multiplies factor and texture; OBJ exporters write Kd meant for untextured display, so a
        // textured material keeps a white factor.
        if (out.baseColorTexture >= 0)
          out.baseColorFactor = {1.0f, 1.0f, 1.0f, m.opacity};
        else
          out.baseColorFactor = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.opacity};
      }
      scan.materials.push_back(out);
    }
    return material_of;
  }

  struct LoadedMaterial {
    MtlMaterial material;
    fs::path library;
  };

  fs::path obj_;
  fs::path root_;
  std::set<fs::path> loaded_libraries_;
  const ScanReadOptions& options_;
  Progress& progress_;
  std::map<std::string, LoadedMaterial> materials_;  // the first library that defines a name wins
  std::map<fs::path, int> texture_ids_;
};

}  // namespace

Scan read_obj(const std::filesystem::path& objPath, const ScanReadOptions& options, Progress& progress) {
  return ObjReader(objPath, options, progress).read();
}

}  // namespace texmesh
