#include "texmesh/level_reader.h"

#include <string>

#include "texmesh/accessor_data.h"
#include "texmesh/user_error.h"

namespace texmesh {

LevelGeometry read_level_geometry(const tinygltf::Model& model, const StreamingExtension& ext, std::size_t level) {
  if (level >= ext.levels.size()) throw UserError("level " + std::to_string(level) + " does not exist");
  LevelGeometry g;
  const std::string at = std::string("/extensions/") + kExtensionName + "/levels/";
  const auto& attributes = ext.levels[0].vertices;
  for (std::size_t k = 0; k <= level; ++k) {
    const Level& l = ext.levels[k];
    const std::size_t before = g.vertexCount();
    for (const auto& [name, accessor] : attributes) {
      const auto it = l.vertices.find(name);
      if (it == l.vertices.end()) throw UserError(at + std::to_string(k) + "/vertices/" + name + ": missing (level 0 has it)");
      const std::vector<float> data = read_float_accessor(model, it->second);
      std::vector<float>* target = name == "POSITION" ? &g.positions
                                   : name == "NORMAL" ? &g.normals
                                   : name == "TEXCOORD_0" ? &g.texcoords
                                   : name == "COLOR_0" ? &g.colors
                                                       : nullptr;
      if (target) target->insert(target->end(), data.begin(), data.end());
    }
    if (g.vertexCount() != l.vertexCount)
      throw UserError(at + std::to_string(k) + "/vertexCount: the vertex blocks of levels 0.." + std::to_string(k) + " hold " +
                      std::to_string(g.vertexCount()) + " vertices, not " + std::to_string(l.vertexCount));
    if (g.vertexCount() <= before && k > 0) throw UserError(at + std::to_string(k) + "/vertexCount: adds no vertices");
  }
  const Level& l = ext.levels[level];
  for (std::size_t p = 0; p < l.primitives.size(); ++p) {
    LevelGeometry::Part part;
    part.material = l.primitives[p].material;
    part.indices = read_index_accessor(model, l.primitives[p].indices);
    if (part.indices.size() % 3) throw UserError(at + std::to_string(level) + "/primitives/" + std::to_string(p) + "/indices: not whole triangles");
    for (std::uint32_t i : part.indices)
      if (i >= l.vertexCount)
        throw UserError(at + std::to_string(level) + "/primitives/" + std::to_string(p) + "/indices: index " + std::to_string(i) +
                        " is outside the level's vertices [0, " + std::to_string(l.vertexCount) + ")");
    g.primitives.push_back(std::move(part));
  }
  return g;
}

}  // namespace texmesh
