#include "bundle_fetch.h"

#include <algorithm>
#include <set>

#include "texmesh/gltf_container.h"
#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

tinygltf::Value to_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return tinygltf::Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: {
      const double d = j.get<double>();
      if (d >= -2147483648.0 && d <= 2147483647.0) return tinygltf::Value(j.get<int>());
      return tinygltf::Value(d);
    }
    case nlohmann::json::value_t::number_float: return tinygltf::Value(j.get<double>());
    case nlohmann::json::value_t::string: return tinygltf::Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& e : j) a.push_back(to_value(e));
      return tinygltf::Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object o;
      for (const auto& [k, v] : j.items()) o[k] = to_value(v);
      return tinygltf::Value(std::move(o));
    }
    default: return tinygltf::Value();
  }
}

// The buffer an accessor's bytes come from: its view's, or with `compressed` the view's
// EXT_meshopt_compression copy where it has one.
int buffer_of_accessor(const nlohmann::json& doc, int accessor, bool compressed) {
  const auto& a = doc.at("accessors").at(std::size_t(accessor));
  const auto& view = doc.at("bufferViews").at(a.at("bufferView").get<std::size_t>());
  if (compressed && view.contains("extensions") && view["extensions"].contains("EXT_meshopt_compression"))
    return view["extensions"]["EXT_meshopt_compression"].at("buffer").get<int>();
  return view.at("buffer").get<int>();
}

struct Served {
  const CoreDocument* core;
  const std::map<std::string, std::vector<std::uint8_t>>* fetched;
};

bool exists(const std::string&, void*) { return true; }
std::string expand(const std::string& path, void*) { return path; }
bool write_nothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

bool read_served(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto* s = static_cast<const Served*>(user);
  const auto it = s->fetched->find(path);
  if (it != s->fetched->end()) {
    *out = it->second;
    return true;
  }
  for (std::size_t b = 0; b < s->core->bufferUris.size(); ++b)
    if (s->core->bufferUris[b] == path) {
      out->assign(std::size_t(s->core->bufferLengths[b]), 0);  // not needed by this level: never read
      return true;
    }
  if (err) *err += "not fetched: " + path;
  return false;
}

}  // namespace

CoreDocument read_core(std::vector<std::uint8_t> file, const std::string& core) {
  CoreDocument d;
  d.file = std::move(file);
  const GltfContainer container = split_gltf_container(d.file, core);
  d.glb = container.glb;
  d.doc = parse_gltf_json(container.jsonText, core);
  if (!d.doc.is_object()) throw UserError(core + ": not a glTF file (its JSON is not an object)");
  check_declared_buffer_bytes(d.doc, core);  // before any buffer is fetched or made room for
  try {
    if (!d.doc.contains("extensions") || !d.doc["extensions"].contains(kExtensionName))
      throw UserError(core + ": the bundle has no " + std::string(kExtensionName) + " extension: nothing to stream");
    d.ext = extension_from_value(to_value(d.doc["extensions"][kExtensionName]));
    for (const auto& b : d.doc.at("buffers")) {
      d.bufferUris.push_back(b.value("uri", std::string()));
      d.bufferLengths.push_back(b.at("byteLength").get<std::uint64_t>());
    }
    const auto& prim = d.doc.at("meshes").at(std::size_t(d.ext.mesh)).at("primitives").at(0);
    const auto& pos = d.doc.at("accessors").at(prim.at("attributes").at("POSITION").get<std::size_t>());
    d.positionMin = pos.at("min").get<std::vector<double>>();
    d.positionMax = pos.at("max").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw UserError(core + ": malformed glTF: " + e.what());
  }
  return d;
}

std::vector<int> level_buffers(const CoreDocument& core, std::size_t level, bool compressed) {
  std::set<int> wanted;
  try {
    for (std::size_t k = 0; k <= level; ++k)
      for (const auto& [name, accessor] : core.ext.levels[k].vertices) wanted.insert(buffer_of_accessor(core.doc, accessor, compressed));
    for (const auto& p : core.ext.levels[level].primitives) wanted.insert(buffer_of_accessor(core.doc, p.indices, compressed));
  } catch (const nlohmann::json::exception& e) {
    throw UserError(std::string("malformed glTF: ") + e.what());
  }
  std::vector<int> out;
  for (int b : wanted)
    if (b > 0 && std::size_t(b) < core.bufferUris.size() && !core.bufferUris[std::size_t(b)].empty()) out.push_back(b);
  return out;
}

MeshStep next_mesh_step(const CoreDocument& core, std::size_t current, std::size_t wanted, const std::set<int>& held,
                        const std::function<double(double, std::size_t)>& seconds_for, double seconds, bool compressed) {
  MeshStep step;
  for (std::size_t l = wanted; l > current; --l) {
    std::vector<int> need = level_buffers(core, l, compressed);
    std::uint64_t missing = 0;
    std::size_t requests = 0;
    for (int b : need)
      if (!held.contains(b)) {
        missing += core.bufferLengths[std::size_t(b)];
        ++requests;
      }
    step.estimate = seconds_for(double(missing), requests);
    if (step.estimate <= seconds) {
      step.level = l;
      step.buffers = std::move(need);
      return step;
    }
  }
  return step;
}

std::vector<ByteRange> table_ranges(const CoreDocument& core, std::size_t level, bool rate_distortion, bool progressive) {
  constexpr std::uint64_t kMergeGap = 4096;  // cheaper to fetch than a request of its own
  std::vector<ByteRange> views;
  auto add = [&](int view) {
    if (view < 0) return;
    const auto& v = core.doc.at("bufferViews").at(std::size_t(view));
    if (v.at("buffer").get<int>() != core.ext.tables) throw UserError("a tile table's buffer view is not in the tables buffer");
    views.push_back({v.value("byteOffset", std::uint64_t(0)), v.at("byteLength").get<std::uint64_t>()});
  };
  // The rd policy plans over the rate-distortion tables only when every texture has them; the stream is
  // read only when every texture has one.
  for (const TiledTexture& t : core.ext.textures) {
    rate_distortion = rate_distortion && t.rateDistortion;
    progressive = progressive && t.progressive && t.rateDistortion;
  }
  try {
    for (const TiledTexture& t : core.ext.textures) {
      add(t.usedTiles);
      if (progressive) {  // its steps, and the fallback's distortions their gains start from
        for (int view : {t.rateDistortion->fallbackDistortions, t.progressive->tileStrips, t.progressive->scanSizes, t.progressive->steps, t.progressive->stepDistortions})
          add(view);
        continue;
      }
      add(t.sizes);
      if (rate_distortion) {
        const RateDistortion& rd = *t.rateDistortion;
        for (int view : {rd.distortions, rd.fallbackDistortions, rd.lambda.values, rd.lambda.totalSizes, rd.lambda.qualities}) add(view);
      } else if (level < t.scales.size()) {
        add(t.scales[level].featureCounts);
        add(t.scales[level].gamma.totalSizes);
        add(t.scales[level].gamma.qualities);
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw UserError(std::string("malformed glTF: ") + e.what());
  }
  std::sort(views.begin(), views.end(), [](const ByteRange& a, const ByteRange& b) { return a.offset < b.offset; });
  std::vector<ByteRange> merged;
  for (const ByteRange& v : views) {
    if (!merged.empty() && v.offset <= merged.back().offset + merged.back().length + kMergeGap) {
      merged.back().length = std::max(merged.back().offset + merged.back().length, v.offset + v.length) - merged.back().offset;
    } else {
      merged.push_back(v);
    }
  }
  return merged;
}

tinygltf::Model parse_core(const CoreDocument& core, const std::map<std::string, std::vector<std::uint8_t>>& fetched) {
  Served served{&core, &fetched};
  const tinygltf::FsCallbacks fs{exists, expand, read_served, write_nothing, &served};
  return load_gltf_bytes(core.file, "", &fs, "the bundle");
}

}  // namespace texmesh
