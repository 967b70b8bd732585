#include "texmesh/extension.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "texmesh/reader_limits.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

using Value = tinygltf::Value;

const std::string kRoot = std::string("/extensions/") + kExtensionName;

// --- writing ---

Value number(double v) { return Value(v); }
Value integer(std::int64_t v) {
  if (v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) return Value(static_cast<int>(v));
  return Value(static_cast<double>(v));  // tinygltf's integers are 32-bit; JSON does not care
}
Value string(const std::string& s) { return Value(s); }

Value level_value(const Level& l) {
  Value::Object o;
  o["scale"] = integer(l.scale);
  o["sigma"] = number(l.sigma);
  o["vertexCount"] = integer(l.vertexCount);
  o["triangleCount"] = integer(l.triangleCount);
  o["featurePointCount"] = integer(l.featurePointCount);
  o["geometricError"] = Value(Value::Object{{"max", number(l.error.max)}, {"rms", number(l.error.rms)}});
  Value::Object vertices;
  for (const auto& [name, accessor] : l.vertices) vertices[name] = integer(accessor);
  o["vertices"] = Value(std::move(vertices));
  Value::Array prims;
  for (const auto& p : l.primitives) prims.push_back(Value(Value::Object{{"material", integer(p.material)}, {"indices", integer(p.indices)}}));
  o["primitives"] = Value(std::move(prims));
  return Value(std::move(o));
}

Value scale_value(const TileScale& s) {
  Value::Object o;
  o["defaultQuality"] = integer(s.defaultQuality);
  o["qualityRange"] = Value(Value::Array{integer(s.qualityRange[0]), integer(s.qualityRange[1])});
  o["deltaQ"] = number(s.deltaQ);
  o["meanEta"] = number(s.meanEta);
  o["featurePoints"] = integer(s.featurePoints);
  o["featureCounts"] = integer(s.featureCounts);
  o["gamma"] = Value(Value::Object{{"first", number(s.gamma.first)},
                                   {"step", number(s.gamma.step)},
                                   {"count", integer(s.gamma.count)},
                                   {"totalSizes", integer(s.gamma.totalSizes)},
                                   {"qualities", integer(s.gamma.qualities)}});
  return Value(std::move(o));
}

Value rate_distortion_value(const RateDistortion& r) {
  Value::Object o;
  o["weighting"] = string(r.weighting);
  o["coveredTexels"] = integer(std::int64_t(r.coveredTexels));
  o["mipLevels"] = integer(r.mipLevels);
  o["distortions"] = integer(r.distortions);
  o["fallbackDistortions"] = integer(r.fallbackDistortions);
  o["lambda"] = Value(Value::Object{{"count", integer(r.lambda.count)},
                                    {"values", integer(r.lambda.values)},
                                    {"totalSizes", integer(r.lambda.totalSizes)},
                                    {"qualities", integer(r.lambda.qualities)}});
  return Value(std::move(o));
}

Value range_value(const ByteRange& r) { return Value(Value::Array{integer(std::int64_t(r.offset)), integer(std::int64_t(r.length))}); }

Value progressive_value(const ProgressiveTiles& p) {
  Value::Object o;
  o["uri"] = string(p.uri);
  o["byteLength"] = integer(std::int64_t(p.byteLength));
  o["headerLength"] = integer(std::int64_t(p.headerLength));
  o["scans"] = integer(p.scans);
  o["stepCount"] = integer(p.stepCount);
  Value::Array strips;
  for (const StreamStrip& s : p.strips) {
    Value::Array markers;
    for (const ByteRange& r : s.scanMarkers) markers.push_back(range_value(r));
    strips.push_back(Value(Value::Object{{"frame", range_value(s.frame)}, {"scanMarkers", Value(std::move(markers))}}));
  }
  o["strips"] = Value(std::move(strips));
  o["tileStrips"] = integer(p.tileStrips);
  o["scanSizes"] = integer(p.scanSizes);
  o["steps"] = integer(p.steps);
  o["stepDistortions"] = integer(p.stepDistortions);
  return Value(std::move(o));
}

Value texture_value(const TiledTexture& t) {
  Value::Object o;
  o["texture"] = integer(t.texture);
  o["width"] = integer(t.width);
  o["height"] = integer(t.height);
  o["tileWidth"] = integer(t.tileWidth);
  o["tileHeight"] = integer(t.tileHeight);
  o["columns"] = integer(t.columns);
  o["rows"] = integer(t.rows);
  Value::Array q;
  for (int v : t.qualities) q.push_back(integer(v));
  o["qualities"] = Value(std::move(q));
  if (!t.tileUri.empty()) o["tileUri"] = string(t.tileUri);
  o["jpegTablesUri"] = string(t.jpegTablesUri);
  if (!t.packUri.empty()) o["packUri"] = string(t.packUri);
  o["sizes"] = integer(t.sizes);
  o["usedTiles"] = integer(t.usedTiles);
  Value::Array scales;
  for (const auto& s : t.scales) scales.push_back(scale_value(s));
  o["scales"] = Value(std::move(scales));
  if (t.rateDistortion) o["rateDistortion"] = rate_distortion_value(*t.rateDistortion);
  if (t.progressive) o["progressive"] = progressive_value(*t.progressive);
  return Value(std::move(o));
}

// --- reading, with a JSON pointer in every error ---

class Reader {
 public:
  [[noreturn]] static void fail(const std::string& pointer, const std::string& reason) { throw UserError(pointer + ": " + reason); }

  static const Value& member(const Value& o, const std::string& key, const std::string& at) {
    if (!o.IsObject()) fail(at, "must be an object");
    if (!o.Has(key)) fail(at + "/" + key, "is required");
    return o.Get(key);
  }

  static double get_number(const Value& o, const std::string& key, const std::string& at, double lo, double hi) {
    const Value& v = member(o, key, at);
    if (!v.IsNumber()) fail(at + "/" + key, "must be a number");
    const double d = v.GetNumberAsDouble();
    if (!std::isfinite(d) || d < lo || d > hi) fail(at + "/" + key, "must be in [" + fmt(lo) + ", " + fmt(hi) + "]");
    return d;
  }

  static std::int64_t get_integer(const Value& o, const std::string& key, const std::string& at, std::int64_t lo, std::int64_t hi) {
    const Value& v = member(o, key, at);
    if (!v.IsNumber()) fail(at + "/" + key, "must be an integer");
    const double d = v.GetNumberAsDouble();
    if (!std::isfinite(d) || std::floor(d) != d) fail(at + "/" + key, "must be an integer");
    if (d < double(lo) || d > double(hi)) fail(at + "/" + key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<std::int64_t>(d);
  }

  static int get_index(const Value& o, const std::string& key, const std::string& at) {
    return static_cast<int>(get_integer(o, key, at, 0, std::numeric_limits<int>::max()));
  }

  static std::string get_string(const Value& o, const std::string& key, const std::string& at) {
    const Value& v = member(o, key, at);
    if (!v.IsString()) fail(at + "/" + key, "must be a string");
    return v.Get<std::string>();
  }

  static const Value::Array& get_array(const Value& o, const std::string& key, const std::string& at, std::size_t min, std::size_t max) {
    const Value& v = member(o, key, at);
    if (!v.IsArray()) fail(at + "/" + key, "must be an array");
    const auto& a = v.Get<Value::Array>();
    if (a.size() < min || a.size() > max)
      fail(at + "/" + key, "must have " + std::to_string(min) + " to " + std::to_string(max) + " items, has " + std::to_string(a.size()));
    return a;
  }

 private:
  static std::string fmt(double d) {
    if (d == std::numeric_limits<double>::max()) return "max";
    std::string s = std::to_string(d);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
};

constexpr std::int64_t kU32 = 0xFFFFFFFFll;
constexpr double kHuge = std::numeric_limits<double>::max();

Level read_level(const Value& v, const std::string& at) {
  Level l;
  l.scale = static_cast<int>(Reader::get_integer(v, "scale", at, 0, 1000));
  l.sigma = Reader::get_number(v, "sigma", at, 0, kHuge);
  l.vertexCount = static_cast<std::uint32_t>(Reader::get_integer(v, "vertexCount", at, 3, kU32));
  l.triangleCount = static_cast<std::uint32_t>(Reader::get_integer(v, "triangleCount", at, 1, kU32));
  l.featurePointCount = static_cast<std::uint32_t>(Reader::get_integer(v, "featurePointCount", at, 0, kU32));
  const Value& err = Reader::member(v, "geometricError", at);
  l.error.max = Reader::get_number(err, "max", at + "/geometricError", 0, kHuge);
  l.error.rms = Reader::get_number(err, "rms", at + "/geometricError", 0, kHuge);
  const Value& vertices = Reader::member(v, "vertices", at);
  if (!vertices.IsObject()) Reader::fail(at + "/vertices", "must be an object");
  for (const auto& key : vertices.Keys()) l.vertices[key] = Reader::get_index(vertices, key, at + "/vertices");
  if (!l.vertices.count("POSITION")) Reader::fail(at + "/vertices/POSITION", "is required");
  const auto& prims = Reader::get_array(v, "primitives", at, 1, kMaxLevelPrimitives);
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const std::string p = at + "/primitives/" + std::to_string(i);
    l.primitives.push_back({Reader::get_index(prims[i], "material", p), Reader::get_index(prims[i], "indices", p)});
  }
  return l;
}

TileScale read_scale(const Value& v, const std::string& at) {
  TileScale s;
  s.defaultQuality = static_cast<int>(Reader::get_integer(v, "defaultQuality", at, 1, 100));
  const auto& range = Reader::get_array(v, "qualityRange", at, 2, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string p = at + "/qualityRange/" + std::to_string(i);
    if (!range[i].IsNumber() || std::floor(range[i].GetNumberAsDouble()) != range[i].GetNumberAsDouble())
      Reader::fail(p, "must be an integer");
    const double q = range[i].GetNumberAsDouble();
    if (q < 1 || q > 100) Reader::fail(p, "must be in [1, 100]");
    s.qualityRange[i] = static_cast<int>(q);
  }
  s.deltaQ = Reader::get_number(v, "deltaQ", at, 0, 100);
  s.meanEta = Reader::get_number(v, "meanEta", at, 0, 1);
  s.featurePoints = static_cast<std::uint32_t>(Reader::get_integer(v, "featurePoints", at, 0, kU32));
  s.featureCounts = Reader::get_index(v, "featureCounts", at);
  const Value& g = Reader::member(v, "gamma", at);
  const std::string gp = at + "/gamma";
  s.gamma.first = Reader::get_number(g, "first", gp, -1, 2);
  s.gamma.step = Reader::get_number(g, "step", gp, 1e-6, 1);
  s.gamma.count = static_cast<std::uint32_t>(Reader::get_integer(g, "count", gp, 1, 10001));
  s.gamma.totalSizes = Reader::get_index(g, "totalSizes", gp);
  s.gamma.qualities = Reader::get_index(g, "qualities", gp);
  return s;
}

RateDistortion read_rate_distortion(const Value& v, const std::string& at) {
  RateDistortion r;
  r.weighting = Reader::get_string(v, "weighting", at);
  if (r.weighting != "surface" && r.weighting != "texel") Reader::fail(at + "/weighting", "must be \"surface\" or \"texel\"");
  r.coveredTexels = static_cast<std::uint64_t>(Reader::get_integer(v, "coveredTexels", at, 0, std::int64_t(1) << 32));
  if (v.Has("mipLevels")) r.mipLevels = static_cast<int>(Reader::get_integer(v, "mipLevels", at, 1, 16));
  r.distortions = Reader::get_index(v, "distortions", at);
  r.fallbackDistortions = Reader::get_index(v, "fallbackDistortions", at);
  const Value& l = Reader::member(v, "lambda", at);
  const std::string lp = at + "/lambda";
  r.lambda.count = static_cast<std::uint32_t>(Reader::get_integer(l, "count", lp, 1, 10001));
  r.lambda.values = Reader::get_index(l, "values", lp);
  r.lambda.totalSizes = Reader::get_index(l, "totalSizes", lp);
  r.lambda.qualities = Reader::get_index(l, "qualities", lp);
  return r;
}

constexpr std::int64_t kMaxBytes = std::int64_t(1) << 40;

ByteRange read_range(const Value& v, const std::string& at) {
  if (!v.IsArray() || v.ArrayLen() != 2) Reader::fail(at, "must be [offset, length]");
  ByteRange r;
  for (int i = 0; i < 2; ++i) {
    const Value& n = v.Get(i);
    const double d = n.IsNumber() ? n.GetNumberAsDouble() : -1;
    if (!(d >= 0 && d <= double(kMaxBytes)) || std::floor(d) != d) Reader::fail(at + "/" + std::to_string(i), "must be an integer in [0, 2^40]");
    (i ? r.length : r.offset) = std::uint64_t(d);
  }
  return r;
}

ProgressiveTiles read_progressive(const Value& v, const std::string& at) {
  ProgressiveTiles p;
  p.uri = Reader::get_string(v, "uri", at);
  p.byteLength = std::uint64_t(Reader::get_integer(v, "byteLength", at, 0, kMaxBytes));
  p.headerLength = std::uint64_t(Reader::get_integer(v, "headerLength", at, 0, kMaxBytes));
  p.scans = std::uint32_t(Reader::get_integer(v, "scans", at, 1, 255));
  p.stepCount = std::uint32_t(Reader::get_integer(v, "stepCount", at, 0, 65536));
  const auto& strips = Reader::get_array(v, "strips", at, 1, 256);
  for (std::size_t i = 0; i < strips.size(); ++i) {
    const std::string sp = at + "/strips/" + std::to_string(i);
    StreamStrip s;
    s.frame = read_range(Reader::member(strips[i], "frame", sp), sp + "/frame");
    const auto& markers = Reader::get_array(strips[i], "scanMarkers", sp, p.scans, p.scans);
    for (std::size_t k = 0; k < markers.size(); ++k) s.scanMarkers.push_back(read_range(markers[k], sp + "/scanMarkers/" + std::to_string(k)));
    p.strips.push_back(std::move(s));
  }
  p.tileStrips = Reader::get_index(v, "tileStrips", at);
  p.scanSizes = Reader::get_index(v, "scanSizes", at);
  p.steps = Reader::get_index(v, "steps", at);
  p.stepDistortions = Reader::get_index(v, "stepDistortions", at);
  return p;
}

TiledTexture read_texture(const Value& v, const std::string& at) {
  TiledTexture t;
  t.texture = Reader::get_index(v, "texture", at);
  t.width = static_cast<std::uint32_t>(Reader::get_integer(v, "width", at, 1, 65536));
  t.height = static_cast<std::uint32_t>(Reader::get_integer(v, "height", at, 1, 65536));
  if (std::uint64_t(t.width) * t.height > kMaxTexturePixels)
    Reader::fail(at + "/width", std::to_string(t.width) + "x" + std::to_string(t.height) + " texels, more than a reader holds (" +
                                    std::to_string(kMaxTexturePixels) + ")");
  t.tileWidth = static_cast<std::uint32_t>(Reader::get_integer(v, "tileWidth", at, 1, 65536));
  t.tileHeight = static_cast<std::uint32_t>(Reader::get_integer(v, "tileHeight", at, 1, 65536));
  t.columns = static_cast<std::uint32_t>(Reader::get_integer(v, "columns", at, 1, 16));
  t.rows = static_cast<std::uint32_t>(Reader::get_integer(v, "rows", at, 1, 16));
  const auto& q = Reader::get_array(v, "qualities", at, 1, 100);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::string p = at + "/qualities/" + std::to_string(i);
    if (!q[i].IsNumber() || std::floor(q[i].GetNumberAsDouble()) != q[i].GetNumberAsDouble()) Reader::fail(p, "must be an integer");
    const double d = q[i].GetNumberAsDouble();
    if (d < 1 || d > 100) Reader::fail(p, "must be in [1, 100]");
    t.qualities.push_back(static_cast<int>(d));
  }
  if (v.Has("tileUri")) t.tileUri = Reader::get_string(v, "tileUri", at);
  t.jpegTablesUri = Reader::get_string(v, "jpegTablesUri", at);
  if (v.Has("packUri")) t.packUri = Reader::get_string(v, "packUri", at);
  if (t.tileUri.empty() && t.packUri.empty()) Reader::fail(at + "/tileUri", "a tiled texture needs tileUri, packUri or both");
  t.sizes = Reader::get_index(v, "sizes", at);
  t.usedTiles = Reader::get_index(v, "usedTiles", at);
  const auto& scales = Reader::get_array(v, "scales", at, 1, 64);
  for (std::size_t i = 0; i < scales.size(); ++i) t.scales.push_back(read_scale(scales[i], at + "/scales/" + std::to_string(i)));
  if (v.Has("rateDistortion")) t.rateDistortion = read_rate_distortion(v.Get("rateDistortion"), at + "/rateDistortion");
  if (v.Has("progressive")) {
    if (!t.rateDistortion) Reader::fail(at + "/progressive", "needs rateDistortion (the tiles' fallback distortions)");
    t.progressive = read_progressive(v.Get("progressive"), at + "/progressive");
  }
  return t;
}

}  // namespace

tinygltf::Value to_value(const StreamingExtension& ext) {
  Value::Object o;
  o["version"] = integer(ext.version);
  o["mesh"] = integer(ext.mesh);
  o["fallbackLevel"] = integer(ext.fallbackLevel);
  Value::Array levels;
  for (const auto& l : ext.levels) levels.push_back(level_value(l));
  o["levels"] = Value(std::move(levels));
  if (!ext.textures.empty()) {
    Value::Array textures;
    for (const auto& t : ext.textures) textures.push_back(texture_value(t));
    o["textures"] = Value(std::move(textures));
    o["tables"] = integer(ext.tables);
  }
  return Value(std::move(o));
}

StreamingExtension extension_from_value(const tinygltf::Value& v) {
  StreamingExtension ext;
  if (!v.IsObject()) Reader::fail(kRoot, "must be an object");
  ext.version = static_cast<int>(Reader::get_integer(v, "version", kRoot, 1, 1000));
  if (ext.version != kExtensionVersion)
    Reader::fail(kRoot + "/version", "version " + std::to_string(ext.version) + " is not supported (this reader knows 1)");
  ext.mesh = Reader::get_index(v, "mesh", kRoot);
  ext.fallbackLevel = Reader::get_index(v, "fallbackLevel", kRoot);
  const auto& levels = Reader::get_array(v, "levels", kRoot, 1, 64);
  for (std::size_t i = 0; i < levels.size(); ++i) ext.levels.push_back(read_level(levels[i], kRoot + "/levels/" + std::to_string(i)));
  if (v.Has("textures")) {
    const auto& textures = Reader::get_array(v, "textures", kRoot, 0, kMaxTiledTextures);
    std::uint64_t texels = 0;
    for (std::size_t i = 0; i < textures.size(); ++i) {
      ext.textures.push_back(read_texture(textures[i], kRoot + "/textures/" + std::to_string(i)));
      texels += std::uint64_t(ext.textures.back().width) * ext.textures.back().height;
      if (texels > kMaxBundleTexels)
        Reader::fail(kRoot + "/textures/" + std::to_string(i), "the textures hold more than " + std::to_string(kMaxBundleTexels) + " texels together, more than a reader holds");
    }
    ext.tables = Reader::get_index(v, "tables", kRoot);
  }
  return ext;
}

bool has_extension(const tinygltf::Model& model) { return model.extensions.count(kExtensionName) > 0; }

StreamingExtension read_extension(const tinygltf::Model& model) {
  const auto it = model.extensions.find(kExtensionName);
  if (it == model.extensions.end()) throw UserError(std::string("the file has no ") + kExtensionName + " extension");
  return extension_from_value(it->second);
}

void write_extension(tinygltf::Model& model, const StreamingExtension& ext) {
  model.extensions[kExtensionName] = to_value(ext);
  if (std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), kExtensionName) == model.extensionsUsed.end())
    model.extensionsUsed.push_back(kExtensionName);
}

}  // namespace texmesh
