#include "texmesh/tile_tables.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "texmesh/accessor_data.h"
#include "texmesh/rate_distortion.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

template <typename T>
std::vector<T> read_table(const tinygltf::Model& model, int view, std::size_t count, const std::string& pointer) {
  std::span<const std::uint8_t> bytes;
  try {
    bytes = buffer_view_bytes(model, view);
  } catch (const UserError& e) {
    throw UserError(pointer + ": " + e.what());
  }
  if (bytes.size() != count * sizeof(T))
    throw UserError(pointer + ": buffer view " + std::to_string(view) + " holds " + std::to_string(bytes.size()) + " bytes, the table needs " +
                    std::to_string(count * sizeof(T)));
  std::vector<T> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    T v = 0;
    for (std::size_t b = 0; b < sizeof(T); ++b) v |= T(bytes[i * sizeof(T) + b]) << (8 * b);
    out[i] = v;
  }
  return out;
}

template <typename T>
std::vector<std::uint8_t> little_endian(const std::vector<T>& values) {
  std::vector<std::uint8_t> out(values.size() * sizeof(T));
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t b = 0; b < sizeof(T); ++b) out[i * sizeof(T) + b] = static_cast<std::uint8_t>(values[i] >> (8 * b));
  return out;
}

// std::bit_cast, which the WebAssembly build's libc++ lacks.
template <typename To, typename From>
To same_bits(From from) {
  static_assert(sizeof(To) == sizeof(From));
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
}

// Empty when every value a reader indexes with or sums is usable, else what is not.
std::string unusable_value(const TiledTexture& texture, const TileTables& tables) {
  const std::size_t ladder = texture.qualities.size();
  for (std::size_t s = 0; s < tables.scales.size(); ++s)
    for (std::uint8_t q : tables.scales[s].qualities)
      if (q >= ladder) return "scale " + std::to_string(s) + ": a Gamma choice " + std::to_string(q) + " past the ladder of " + std::to_string(ladder);
  if (!tables.rd) return {};
  for (std::uint8_t q : tables.rd->qualities)
    if (q >= ladder && q != kKeepFallback) return "a rate-distortion choice " + std::to_string(q) + " past the ladder of " + std::to_string(ladder);
  for (const std::vector<float>* d : {&tables.rd->distortions, &tables.rd->fallbackDistortions})
    for (float e : *d)
      if (!std::isfinite(e) || e < 0) return "a distortion that is not a finite value >= 0";
  for (double l : tables.rd->lambdas)
    if (!std::isfinite(l)) return "a slope that is not finite";
  return {};
}

}  // namespace

std::vector<std::uint8_t> table_bytes(const std::vector<std::uint16_t>& values) { return little_endian(values); }
std::vector<std::uint8_t> table_bytes(const std::vector<std::uint32_t>& values) { return little_endian(values); }
std::vector<std::uint8_t> table_bytes(const std::vector<std::uint64_t>& values) { return little_endian(values); }
std::vector<std::uint8_t> table_bytes(const std::vector<float>& values) {
  std::vector<std::uint32_t> bits(values.size());
  std::transform(values.begin(), values.end(), bits.begin(), [](float v) { return same_bits<std::uint32_t>(v); });
  return little_endian(bits);
}
std::vector<std::uint8_t> table_bytes(const std::vector<double>& values) {
  std::vector<std::uint64_t> bits(values.size());
  std::transform(values.begin(), values.end(), bits.begin(), [](double v) { return same_bits<std::uint64_t>(v); });
  return little_endian(bits);
}

TileTables read_tile_tables_as_stored(const tinygltf::Model& model, const TiledTexture& t, std::size_t index) {
  const std::string at = std::string("/extensions/") + kExtensionName + "/textures/" + std::to_string(index);
  const std::size_t tiles = t.tileCount();
  TileTables out;
  out.sizes = read_table<std::uint32_t>(model, t.sizes, t.qualities.size() * tiles, at + "/sizes");
  out.used = read_table<std::uint8_t>(model, t.usedTiles, tiles, at + "/usedTiles");
  for (std::size_t s = 0; s < t.scales.size(); ++s) {
    const TileScale& scale = t.scales[s];
    const std::string sp = at + "/scales/" + std::to_string(s);
    ScaleTables st;
    st.featureCounts = read_table<std::uint32_t>(model, scale.featureCounts, tiles, sp + "/featureCounts");
    st.totalSizes = read_table<std::uint64_t>(model, scale.gamma.totalSizes, scale.gamma.count, sp + "/gamma/totalSizes");
    st.qualities = read_table<std::uint8_t>(model, scale.gamma.qualities, std::size_t(scale.gamma.count) * tiles, sp + "/gamma/qualities");
    out.scales.push_back(std::move(st));
  }
  if (t.rateDistortion) {
    const RateDistortion& rd = *t.rateDistortion;
    const std::string rp = at + "/rateDistortion";
    RateDistortionTables r;
    auto floats = [](const std::vector<std::uint32_t>& bits) {
      std::vector<float> v(bits.size());
      std::transform(bits.begin(), bits.end(), v.begin(), [](std::uint32_t b) { return same_bits<float>(b); });
      return v;
    };
    r.distortions = floats(read_table<std::uint32_t>(model, rd.distortions, t.qualities.size() * tiles, rp + "/distortions"));
    r.fallbackDistortions = floats(read_table<std::uint32_t>(model, rd.fallbackDistortions, tiles, rp + "/fallbackDistortions"));
    const std::vector<std::uint64_t> lambda_bits = read_table<std::uint64_t>(model, rd.lambda.values, rd.lambda.count, rp + "/lambda/values");
    r.lambdas.resize(lambda_bits.size());
    std::transform(lambda_bits.begin(), lambda_bits.end(), r.lambdas.begin(), [](std::uint64_t b) { return same_bits<double>(b); });
    r.totalSizes = read_table<std::uint64_t>(model, rd.lambda.totalSizes, rd.lambda.count, rp + "/lambda/totalSizes");
    r.qualities = read_table<std::uint8_t>(model, rd.lambda.qualities, std::size_t(rd.lambda.count) * tiles, rp + "/lambda/qualities");
    out.rd = std::move(r);
  }
  return out;
}

ProgressiveTables read_progressive_tables(const tinygltf::Model& model, const TiledTexture& t, std::size_t index, const std::vector<std::uint8_t>& used,
                                          bool check_values) {
  const std::string at = std::string("/extensions/") + kExtensionName + "/textures/" + std::to_string(index) + "/progressive";
  if (!t.progressive) throw UserError(at + ": the texture has no progressive tiles");
  const ProgressiveTiles& pt = *t.progressive;
  const std::size_t tiles = t.tileCount();
  ProgressiveTables p;
  p.tileStrips = read_table<std::uint8_t>(model, pt.tileStrips, tiles, at + "/tileStrips");
  p.scanSizes = read_table<std::uint32_t>(model, pt.scanSizes, tiles * pt.scans, at + "/scanSizes");
  p.steps = read_table<std::uint16_t>(model, pt.steps, std::size_t(pt.stepCount) * 2, at + "/steps");
  const std::vector<std::uint32_t> bits = read_table<std::uint32_t>(model, pt.stepDistortions, pt.stepCount, at + "/stepDistortions");
  p.stepDistortions.resize(bits.size());
  std::transform(bits.begin(), bits.end(), p.stepDistortions.begin(), [](std::uint32_t b) { return same_bits<float>(b); });
  if (!check_values) return p;
  auto fail = [&](const std::string& why) { throw UserError(at + ": " + why); };
  for (std::size_t i = 0; i < tiles && i < used.size(); ++i)
    if (used[i] && p.tileStrips[i] >= pt.strips.size())
      fail("tile " + std::to_string(i) + " in strip " + std::to_string(p.tileStrips[i]) + " of " + std::to_string(pt.strips.size()));
  for (std::size_t i = 0; i + 1 < p.steps.size(); i += 2)
    if (p.steps[i] >= tiles || p.steps[i + 1] == 0 || p.steps[i + 1] > pt.scans)
      fail("step " + std::to_string(i / 2) + " names tile " + std::to_string(p.steps[i]) + " and " + std::to_string(p.steps[i + 1]) + " scans");
  for (float e : p.stepDistortions)
    if (!std::isfinite(e) || e < 0) fail("a step's distortion that is not a finite value >= 0");
  return p;
}

TileTables read_tile_tables(const tinygltf::Model& model, const TiledTexture& t, std::size_t index) {
  TileTables tables = read_tile_tables_as_stored(model, t, index);
  if (const std::string why = unusable_value(t, tables); !why.empty())
    throw UserError(std::string("/extensions/") + kExtensionName + "/textures/" + std::to_string(index) + ": " + why);
  return tables;
}

}  // namespace texmesh
