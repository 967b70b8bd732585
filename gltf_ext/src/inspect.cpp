#include "texmesh/inspect.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_header.h"
#include "texmesh/rate_distortion.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

std::vector<std::uint8_t> image_bytes(const tinygltf::Model& m, const tinygltf::Image& img, const fs::path& dir) {
  if (img.bufferView >= 0 && std::size_t(img.bufferView) < m.bufferViews.size()) {
    const auto& v = m.bufferViews[std::size_t(img.bufferView)];
    const auto& data = m.buffers[std::size_t(v.buffer)].data;
    if (v.byteOffset + v.byteLength <= data.size())
      return {data.begin() + std::ptrdiff_t(v.byteOffset), data.begin() + std::ptrdiff_t(v.byteOffset + v.byteLength)};
    return {};
  }
  std::ifstream in(dir / img.uri, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string human_bytes(std::uint64_t b) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed;
  if (b >= 1000000)
    s << double(b) / 1e6 << " MB";
  else if (b >= 1000)
    s << double(b) / 1e3 << " KB";
  else
    s << b << " B";
  return s.str();
}

}  // namespace

BundleSummary summarize_bundle(const fs::path& path) {
  const tinygltf::Model m = load_gltf(path);
  BundleSummary s;
  s.file = path.string();
  s.generator = m.asset.generator;
  std::ifstream probe(path, std::ios::binary);
  char magic[4] = {};
  probe.read(magic, 4);
  s.glb = std::string(magic, 4) == "glTF";
  for (const auto& mesh : m.meshes) {
    BundleSummary::Mesh out;
    out.name = mesh.name;
    out.primitives = mesh.primitives.size();
    std::set<int> positions;
    std::set<std::string> attributes;
    for (const auto& p : mesh.primitives) {
      for (const auto& [name, accessor] : p.attributes) attributes.insert(name);
      const auto pos = p.attributes.find("POSITION");
      if (pos != p.attributes.end() && positions.insert(pos->second).second && std::size_t(pos->second) < m.accessors.size())
        out.vertices += m.accessors[std::size_t(pos->second)].count;
      if (p.indices >= 0 && std::size_t(p.indices) < m.accessors.size())
        out.triangles += m.accessors[std::size_t(p.indices)].count / 3;
      else if (pos != p.attributes.end() && std::size_t(pos->second) < m.accessors.size())
        out.triangles += m.accessors[std::size_t(pos->second)].count / 3;
    }
    out.attributes.assign(attributes.begin(), attributes.end());
    s.meshes.push_back(out);
  }
  for (const auto& mat : m.materials) {
    const int tex = mat.pbrMetallicRoughness.baseColorTexture.index;
    s.materials.push_back({mat.name, tex, mat.pbrMetallicRoughness.baseColorFactor});
  }
  for (const auto& tex : m.textures) {
    BundleSummary::Texture out;
    if (tex.source >= 0 && std::size_t(tex.source) < m.images.size()) {
      const auto& img = m.images[std::size_t(tex.source)];
      out.uri = img.uri;
      const auto bytes = image_bytes(m, img, path.parent_path());
      out.bytes = bytes.size();
      if (const auto h = read_image_header(bytes)) {
        out.mimeType = h->mimeType;
        out.width = h->width;
        out.height = h->height;
        out.channels = h->channels;
      }
    }
    s.textures.push_back(out);
  }
  for (const auto& b : m.buffers) s.buffers.push_back({b.uri, b.data.size()});
  s.extensionsUsed = m.extensionsUsed;
  s.extensionsRequired = m.extensionsRequired;
  if (has_extension(m)) try {
    const StreamingExtension ext = read_extension(m);
    s.hasExtension = true;
    s.fallbackLevel = ext.fallbackLevel;
    const std::uint32_t finest = ext.levels.back().vertexCount;
    auto view_bytes = [&](int accessor) -> std::uint64_t {
      if (accessor < 0 || std::size_t(accessor) >= m.accessors.size()) return 0;
      const int view = m.accessors[std::size_t(accessor)].bufferView;
      return view >= 0 && std::size_t(view) < m.bufferViews.size() ? m.bufferViews[std::size_t(view)].byteLength : 0;
    };
    for (const Level& l : ext.levels) {
      BundleSummary::LevelRow row;
      row.scale = l.scale;
      row.sigma = l.sigma;
      row.vertices = l.vertexCount;
      row.removed = finest - std::min(finest, l.vertexCount);
      row.triangles = l.triangleCount;
      row.featurePoints = l.featurePointCount;
      row.errorMax = l.error.max;
      row.errorRms = l.error.rms;
      for (const auto& [name, accessor] : l.vertices) row.bytes += view_bytes(accessor);
      for (const auto& p : l.primitives) row.bytes += view_bytes(p.indices);
      s.levels.push_back(row);
    }
    for (std::size_t i = 0; i < ext.textures.size(); ++i) {
      const TiledTexture& t = ext.textures[i];
      TileTables tables = read_tile_tables(m, t, i);
      if (t.progressive) tables.progressive = read_progressive_tables(m, t, i, tables.used);
      BundleSummary::TiledTextureRow row;
      row.texture = t.texture;
      row.width = t.width, row.height = t.height, row.tileWidth = t.tileWidth, row.tileHeight = t.tileHeight;
      row.columns = t.columns, row.rows = t.rows, row.qualities = t.qualities;
      const std::size_t tiles = t.tileCount();
      for (std::size_t k = 0; k < tiles; ++k) row.usedTiles += tables.used[k];
      for (std::size_t q = 0; q < t.qualities.size(); ++q) {
        std::uint64_t bytes = 0;
        for (std::size_t k = 0; k < tiles; ++k)
          if (tables.used[k]) bytes += tables.size(q, k, tiles);
        row.bytesPerQuality.push_back(bytes);
      }
      for (std::size_t sc = 0; sc < t.scales.size(); ++sc) {
        const TileScale& x = t.scales[sc];
        BundleSummary::TiledTextureRow::Scale out{x.defaultQuality, x.qualityRange[0], x.qualityRange[1], x.deltaQ, x.meanEta, x.featurePoints, 0};
        const double g = std::round((x.meanEta - x.gamma.first) / x.gamma.step);
        if (g >= 0 && g < x.gamma.count) out.bytesAtMeanEta = tables.scales[sc].totalSizes[std::size_t(g)];
        row.scales.push_back(out);
      }
      if (t.rateDistortion && tables.rd) {
        const RateDistortionTables& rd = *tables.rd;
        row.hasRateDistortion = true;
        row.weighting = t.rateDistortion->weighting;
        row.coveredTexels = t.rateDistortion->coveredTexels;
        row.mipLevels = t.rateDistortion->mipLevels;
        // PSNR of a total squared error over the covered texels (99 dB for none).
        auto psnr = [&](double se) { return se > 0 ? 10 * std::log10(255.0 * 255.0 * double(row.coveredTexels) / se) : 99.0; };
        double fallback = 0;
        for (std::size_t k = 0; k < tiles; ++k) fallback += tables.used[k] ? rd.fallbackDistortions[k] : 0.0f;
        row.fallbackPsnr = psnr(fallback);
        for (std::size_t q = 0; q < t.qualities.size(); ++q) {
          double se = 0;
          for (std::size_t k = 0; k < tiles; ++k) se += tables.used[k] ? rd.distortions[q * tiles + k] : 0.0f;
          row.psnrPerQuality.push_back(psnr(se));
        }
        for (std::size_t g = 0; g < rd.lambdas.size(); ++g) {
          BundleSummary::TiledTextureRow::RateDistortionRow r{rd.lambdas[g], rd.totalSizes[g], 0, 0};
          double se = 0;
          for (std::size_t k = 0; k < tiles; ++k) {
            if (!tables.used[k]) continue;
            const std::size_t q = rd.qualities[g * tiles + k];
            r.keptFallback += q == kKeepFallback;
            se += q == kKeepFallback ? rd.fallbackDistortions[k] : rd.distortions[q * tiles + k];
          }
          r.psnr = psnr(se);
          row.rateDistortion.push_back(r);
        }
        if (t.progressive && tables.progressive) {
          const ProgressiveTiles& p = *t.progressive;
          const ProgressiveTables& pt = *tables.progressive;
          row.hasProgressive = true;
          row.streamBytes = p.byteLength;
          row.streamHeaderBytes = p.headerLength;
          row.streamSteps = p.stepCount;
          row.streamStrips = std::uint32_t(p.strips.size());
          const std::uint64_t data = p.byteLength - std::min(p.byteLength, p.headerLength);
          std::vector<double> now(rd.fallbackDistortions.begin(), rd.fallbackDistortions.end());
          std::vector<std::uint32_t> have(tiles, 0);
          double se = fallback, bytes = 0;
          std::size_t step = 0;
          for (const double share : {0.1, 0.25, 0.5, 0.75, 1.0}) {
            const double budget = share * double(data);
            for (; step < p.stepCount; ++step) {
              const std::size_t k = pt.steps[2 * step], n = pt.steps[2 * step + 1];
              if (k >= tiles || n > p.scans) break;  // validate reports it
              double b = 0;
              for (std::size_t j = have[k]; j < n; ++j) b += pt.scanSizes[k * p.scans + j];
              if (bytes + b > budget) break;
              bytes += b;
              have[k] = std::uint32_t(std::max<std::size_t>(have[k], n));
              se -= now[k] - pt.stepDistortions[step];
              now[k] = pt.stepDistortions[step];
            }
            row.streamCuts.push_back({std::uint64_t(budget), psnr(se)});
          }
        }
      }
      s.tiledTextures.push_back(row);
    }
  } catch (const UserError& e) {
    throw UserError(path.string() + ": " + e.what());  // the extension's errors name a JSON pointer, not the file
  }
  return s;
}

nlohmann::json to_json(const BundleSummary& s) {
  using nlohmann::json;
  json j;
  j["file"] = s.file;
  j["generator"] = s.generator;
  j["container"] = s.glb ? "glb" : "gltf";
  j["meshes"] = json::array();
  for (const auto& m : s.meshes)
    j["meshes"].push_back({{"name", m.name}, {"primitives", m.primitives}, {"vertices", m.vertices}, {"triangles", m.triangles}, {"attributes", m.attributes}});
  j["materials"] = json::array();
  for (const auto& m : s.materials) {
    json mat = {{"name", m.name}, {"baseColorFactor", m.baseColorFactor}};
    mat["baseColorTexture"] = m.baseColorTexture >= 0 ? json(m.baseColorTexture) : json(nullptr);
    j["materials"].push_back(mat);
  }
  j["textures"] = json::array();
  for (const auto& t : s.textures)
    j["textures"].push_back({{"uri", t.uri}, {"mimeType", t.mimeType}, {"width", t.width}, {"height", t.height}, {"channels", t.channels}, {"bytes", t.bytes}});
  j["buffers"] = json::array();
  for (const auto& b : s.buffers) j["buffers"].push_back({{"uri", b.uri}, {"bytes", b.bytes}});
  j["extensionsUsed"] = s.extensionsUsed;
  j["extensionsRequired"] = s.extensionsRequired;
  if (s.hasExtension) {
    json levels = json::array();
    for (const auto& l : s.levels)
      levels.push_back({{"scale", l.scale}, {"sigma", l.sigma}, {"vertices", l.vertices}, {"verticesRemoved", l.removed},
                        {"triangles", l.triangles}, {"featurePoints", l.featurePoints}, {"errorMax", l.errorMax},
                        {"errorRms", l.errorRms}, {"bytes", l.bytes}});
    json textures = json::array();
    for (const auto& t : s.tiledTextures) {
      json scales = json::array();
      for (const auto& x : t.scales)
        scales.push_back({{"defaultQuality", x.defaultQuality}, {"qualityRange", {x.low, x.high}}, {"deltaQ", x.deltaQ}, {"meanEta", x.meanEta},
                          {"featurePoints", x.featurePoints}, {"bytesAtMeanEta", x.bytesAtMeanEta}});
      json row = {{"texture", t.texture}, {"width", t.width}, {"height", t.height}, {"tileWidth", t.tileWidth}, {"tileHeight", t.tileHeight},
                  {"columns", t.columns}, {"rows", t.rows}, {"usedTiles", t.usedTiles}, {"qualities", t.qualities},
                  {"bytesPerQuality", t.bytesPerQuality}, {"scales", scales}};
      if (t.hasRateDistortion) {
        json rows = json::array();
        for (const auto& r : t.rateDistortion) rows.push_back({{"lambda", r.lambda}, {"bytes", r.bytes}, {"psnr", r.psnr}, {"keptFallback", r.keptFallback}});
        row["rateDistortion"] = {{"weighting", t.weighting}, {"coveredTexels", t.coveredTexels}, {"mipLevels", t.mipLevels}, {"fallbackPsnr", t.fallbackPsnr},
                                 {"psnrPerQuality", t.psnrPerQuality}, {"rows", rows}};
      }
      if (t.hasProgressive) {
        json cuts = json::array();
        for (const auto& c : t.streamCuts) cuts.push_back({{"bytes", c.bytes}, {"psnr", c.psnr}});
        row["progressive"] = {{"bytes", t.streamBytes}, {"headerBytes", t.streamHeaderBytes}, {"steps", t.streamSteps}, {"strips", t.streamStrips}, {"cuts", cuts}};
      }
      textures.push_back(row);
    }
    j["streaming"] = {{"fallbackLevel", s.fallbackLevel}, {"levels", levels}, {"textures", textures}};
  }
  return j;
}

std::string to_text(const BundleSummary& s) {
  std::ostringstream o;
  o << s.file << " (" << (s.glb ? "GLB" : "glTF") << ", generator: " << (s.generator.empty() ? "unknown" : s.generator) << ")\n";
  o << "meshes: " << s.meshes.size() << "\n";
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const auto& m = s.meshes[i];
    o << "  [" << i << "] " << (m.name.empty() ? "(unnamed)" : m.name) << ": " << m.vertices << " vertices, " << m.triangles
      << " triangles, " << m.primitives << " primitive(s); attributes";
    for (const auto& a : m.attributes) o << " " << a;
    o << "\n";
  }
  o << "materials: " << s.materials.size() << "\n";
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    const auto& m = s.materials[i];
    o << "  [" << i << "] " << (m.name.empty() ? "(unnamed)" : m.name);
    if (m.baseColorTexture >= 0) o << ": base colour texture " << m.baseColorTexture;
    else if (m.baseColorFactor.size() == 4)
      o << ": base colour " << m.baseColorFactor[0] << " " << m.baseColorFactor[1] << " " << m.baseColorFactor[2];
    o << "\n";
  }
  o << "textures: " << s.textures.size() << "\n";
  for (std::size_t i = 0; i < s.textures.size(); ++i) {
    const auto& t = s.textures[i];
    o << "  [" << i << "] " << (t.uri.empty() ? "(embedded)" : t.uri) << ": " << t.width << "x" << t.height << " "
      << t.mimeType << ", " << human_bytes(t.bytes) << "\n";
  }
  o << "buffers: " << s.buffers.size() << "\n";
  for (std::size_t i = 0; i < s.buffers.size(); ++i)
    o << "  [" << i << "] " << (s.buffers[i].uri.empty() ? "(GLB binary chunk)" : s.buffers[i].uri) << ": "
      << human_bytes(s.buffers[i].bytes) << " (" << s.buffers[i].bytes << " bytes)\n";
  if (s.hasExtension) {
    o << "levels of detail (" << kExtensionName << "; the core shows level " << s.fallbackLevel << "):\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %5s %5s %12s %9s %9s %9s %8s %12s %12s %10s\n", "level", "scale", "sigma", "vertices", "removed",
                  "faces", "features", "error max", "error rms", "bytes");
    o << line;
    for (std::size_t i = 0; i < s.levels.size(); ++i) {
      const auto& l = s.levels[i];
      std::snprintf(line, sizeof line, "  %5zu %5d %12.6g %9u %9u %9u %8u %12.6g %12.6g %10llu\n", i, l.scale, l.sigma, l.vertices, l.removed,
                    l.triangles, l.featurePoints, l.errorMax, l.errorRms, static_cast<unsigned long long>(l.bytes));
      o << line;
    }
  }
  for (const auto& t : s.tiledTextures) {
    char line[256];
    std::snprintf(line, sizeof line, "tiles of texture %d: %ux%u texels in %ux%u tiles of %ux%u (%u used), %zu qualities %d..%d\n", t.texture, t.width,
                  t.height, t.columns, t.rows, t.tileWidth, t.tileHeight, t.usedTiles, t.qualities.size(), t.qualities.front(), t.qualities.back());
    o << line << "  bytes of the used tiles per quality:";
    for (std::size_t q = 0; q < t.qualities.size(); ++q) o << " q" << t.qualities[q] << "=" << human_bytes(t.bytesPerQuality[q]);
    o << "\n";
    std::snprintf(line, sizeof line, "  %5s %8s %10s %7s %9s %9s %14s\n", "level", "quality", "range", "deltaQ", "features", "mean eta", "bytes at mean");
    o << line;
    for (std::size_t k = 0; k < t.scales.size(); ++k) {
      const auto& x = t.scales[k];
      std::snprintf(line, sizeof line, "  %5zu %8d %6d..%-3d %7.1f %9u %9.3f %14s\n", k, x.defaultQuality, x.low, x.high, x.deltaQ, x.featurePoints,
                    x.meanEta, human_bytes(x.bytesAtMeanEta).c_str());
      o << line;
    }
    if (!t.hasRateDistortion || t.rateDistortion.empty()) continue;
    // Equal bytes, two choices: the equal-slope row against every tile at one quality.
    std::snprintf(line, sizeof line, "  rate-distortion (%s-weighted PSNR over %llu texels, %d mip level%s): fallback %.2f dB; %zu slopes\n",
                  t.weighting.c_str(), static_cast<unsigned long long>(t.coveredTexels), t.mipLevels, t.mipLevels == 1 ? "" : "s", t.fallbackPsnr, t.rateDistortion.size());
    o << line;
    std::snprintf(line, sizeof line, "  %8s %10s %9s %9s %8s\n", "quality", "bytes", "uniform", "equal-slope", "kept");
    o << line;
    for (std::size_t q = 0; q < t.qualities.size(); ++q) {
      // The best equal-slope row within the bytes of quality q.
      const BundleSummary::TiledTextureRow::RateDistortionRow* best = nullptr;
      for (const auto& r : t.rateDistortion)
        if (r.bytes <= t.bytesPerQuality[q] && (!best || r.psnr > best->psnr)) best = &r;
      std::snprintf(line, sizeof line, "  %8d %10s %8.2f dB %8.2f dB %8u\n", t.qualities[q], human_bytes(t.bytesPerQuality[q]).c_str(), t.psnrPerQuality[q],
                    best ? best->psnr : 0.0, best ? best->keptFallback : 0u);
      o << line;
    }
    if (!t.hasProgressive) continue;
    std::snprintf(line, sizeof line, "  progressive stream: %s (header %s), %u steps in %u strip(s); cut at\n", human_bytes(t.streamBytes).c_str(),
                  human_bytes(t.streamHeaderBytes).c_str(), t.streamSteps, t.streamStrips);
    o << line;
    for (const auto& c : t.streamCuts) {
      std::snprintf(line, sizeof line, "  %10s %8.2f dB\n", human_bytes(c.bytes).c_str(), c.psnr);
      o << line;
    }
  }
  if (!s.extensionsUsed.empty()) {
    o << "extensions used:";
    for (const auto& e : s.extensionsUsed) o << " " << e;
    o << "\n";
  }
  return o.str();
}

}  // namespace texmesh
