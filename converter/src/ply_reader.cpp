#include "texmesh/ply_reader.h"

#include <algorithm>
#include <span>

#include "mesh_builder.h"
#include "obj_parser.h"
#include "ply_parser.h"
#include "scan_paths.h"
#include "text_decoding.h"
#include "texmesh/image_io.h"
#include "texmesh/user_error.h"
#include "value_index.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// The faces as the OBJ statements they amount to, so one mesh builder triangulates and welds for both.
ObjData as_obj_statements(const PlyData& ply, std::size_t materials) {
  ObjData soup;
  // Equal values shared (exporters such as assimp write every face its own vertices), so that smooth
  // normals and the levels see one surface.
  const std::size_t vertices = ply.positions.size() / 3;
  std::vector<ObjCorner> vertex(vertices);
  std::vector<float> points;  // xyz rgb
  ValueIndex<6> position_index;
  ValueIndex<3> normal_index;
  ValueIndex<2> uv_index;
  const bool corner_uvs = !ply.cornerTexcoords.empty(), vertex_uvs = !ply.texcoords.empty() && !corner_uvs;
  for (std::size_t v = 0; v < vertices; ++v) {
    float point[6] = {ply.positions[3 * v], ply.positions[3 * v + 1], ply.positions[3 * v + 2], 1.0f, 1.0f, 1.0f};
    if (!ply.colors.empty()) std::copy(&ply.colors[3 * v], &ply.colors[3 * v] + 3, point + 3);
    vertex[v].position = position_index.find_or_add(point, points);
    if (!ply.normals.empty()) vertex[v].normal = normal_index.find_or_add(&ply.normals[3 * v], soup.normals);
    if (vertex_uvs) vertex[v].texcoord = uv_index.find_or_add(&ply.texcoords[2 * v], soup.texcoords);
  }
  for (std::size_t i = 0; i < points.size(); i += 6) {
    soup.positions.insert(soup.positions.end(), points.begin() + std::ptrdiff_t(i), points.begin() + std::ptrdiff_t(i + 3));
    if (!ply.colors.empty()) soup.colors.insert(soup.colors.end(), points.begin() + std::ptrdiff_t(i + 3), points.begin() + std::ptrdiff_t(i + 6));
  }
  const std::size_t faces = ply.faceStarts.size() - 1;
  soup.faces.reserve(faces);
  soup.corners.reserve(ply.corners.size());
  for (std::size_t f = 0; f < faces; ++f) {
    ObjFace face;
    face.firstCorner = std::uint32_t(soup.corners.size());
    face.cornerCount = ply.faceStarts[f + 1] - ply.faceStarts[f];
    face.material = ply.faceTexture.empty() ? 0 : std::uint32_t(ply.faceTexture[f]);
    face.smoothing = 1;  // normals the file lacks are computed smooth
    for (std::uint32_t c = ply.faceStarts[f]; c < ply.faceStarts[f + 1]; ++c) {
      ObjCorner corner = vertex[ply.corners[c]];
      if (corner_uvs) corner.texcoord = uv_index.find_or_add(&ply.cornerTexcoords[2 * std::size_t(c)], soup.texcoords);
      soup.corners.push_back(corner);
    }
    soup.faces.push_back(face);
  }
  for (std::size_t m = 0; m < materials; ++m) {
    soup.materialNames.push_back("texture" + std::to_string(m));
    soup.materialLines.push_back(0);
  }
  return soup;
}

}  // namespace

Scan read_ply(const fs::path& path, const ScanReadOptions& options, Progress& progress) {
  const fs::path ply_path = fs::absolute(path);
  const std::string name = ply_path.string();
  const fs::path root = fs::weakly_canonical(ply_path.parent_path());
  progress.begin("reading " + ply_path.filename().string(), 0);
  const std::string bytes = read_file_bytes(name, options.maxFileBytes);
  progress.end();
  progress.begin("parsing", bytes.size());
  PlyData ply = parse_ply(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), name, {},
                          [&](std::size_t done) { progress.advance(done); });
  progress.end();
  if (ply.faceStarts.size() <= 1)
    throw InputError(name, 0, "no faces to convert (" + std::to_string(ply.positions.size() / 3) + " vertices; point clouds are not supported)");

  Scan scan;
  scan.name = file_safe_name(ply_path.stem().string(), "scan");
  const bool has_uvs = !ply.texcoords.empty() || !ply.cornerTexcoords.empty();
  // One material per texture file (or one untextured material), `texnumber` picking among them.
  const std::size_t materials = std::max<std::size_t>(1, ply.textureFiles.size());
  for (std::int32_t t : ply.faceTexture)
    if (std::size_t(t) >= materials)
      throw InputError(name, 0, "a face's texnumber " + std::to_string(t) + " names no texture (the header names " + std::to_string(ply.textureFiles.size()) + ")");
  // Materials no face uses are left out (a texture named and never picked is not tiled), as for OBJ.
  std::vector<bool> used(materials, false);
  if (ply.faceTexture.empty()) used[0] = true;
  for (std::int32_t t : ply.faceTexture) used[std::size_t(t)] = true;
  std::vector<std::uint32_t> material_of(materials, 0);
  for (std::size_t m = 0; m < materials; ++m) {
    if (!used[m]) continue;
    material_of[m] = std::uint32_t(scan.materials.size());
    Material material;
    material.name = ply.textureFiles.empty() ? "default" : file_safe_name(fs::path(ply.textureFiles[m]).stem().string(), "texture" + std::to_string(m));
    material.baseColorFactor = ply.colors.empty() ? std::array<float, 4>{0.8f, 0.8f, 0.8f, 1.0f} : std::array<float, 4>{1.0f, 1.0f, 1.0f, 1.0f};
    if (!ply.textureFiles.empty() && has_uvs) {
      const fs::path file = resolve_scan_reference(ply.textureFiles[m], ply_path.parent_path(), root, options.allowOutsidePaths, name, 0, "texture");
      std::error_code ec;
      try {
        if (!fs::is_regular_file(file, ec)) throw InputError(name, 0, "texture '" + ply.textureFiles[m] + "' not found", Remedy{"read.allowMissingTexture", "to use a flat material"});
        scan.textures.push_back(probe_image(file, name, 0, options.imageLimits));
        material.baseColorTexture = int(scan.textures.size() - 1);
        material.baseColorFactor = {1.0f, 1.0f, 1.0f, 1.0f};
      } catch (const InputError& e) {
        if (!options.allowMissingTexture) throw;
        progress.notice(e.message() + "; material '" + material.name + "' becomes flat");
      }
    }
    scan.materials.push_back(material);
  }
  if (!ply.textureFiles.empty() && !has_uvs) progress.notice(name + ": names a texture but has no texture coordinates; converted untextured");
  if (ply.textureFiles.empty() && has_uvs) progress.notice(name + ": has texture coordinates but no 'comment TextureFile' line; converted untextured");

  const bool had_normals = !ply.normals.empty();
  const std::uint64_t dropped = ply.facesDropped, other = ply.otherElements;
  ObjData soup = as_obj_statements(ply, materials);
  MeshBuildOptions build;
  build.keepTexcoords = !scan.textures.empty();
  MeshBuildStats stats;
  scan.mesh = build_triangle_mesh(soup, material_of, build, progress, stats);
  if (scan.mesh.triangleCount() == 0) throw InputError(name, 0, "every face is degenerate (repeats a vertex); nothing to convert");

  if (stats.degenerateTrianglesDropped) progress.notice(name + ": dropped " + std::to_string(stats.degenerateTrianglesDropped) + " degenerate triangle(s) that repeat a vertex");
  if (dropped) progress.notice(name + ": ignored " + std::to_string(dropped) + " face(s) with fewer than 3 corners");
  if (other) progress.notice(name + ": read past " + std::to_string(other) + " element type(s) other than vertex and face");
  if (!had_normals) progress.notice(name + ": the file has no normals; computed smooth normals");
  return scan;
}

}  // namespace texmesh
