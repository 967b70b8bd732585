#include <algorithm>
#include <cmath>
#include <string>

#include "texmesh/convert.h"
#include "texmesh/user_error.h"
#include "texture_tiles.h"

namespace texmesh {
namespace {

void require(bool ok, const char* field, const std::string& problem) {
  if (!ok) throw OptionError(field, problem);
}

std::string text(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void check_lod(const LodOptions& o) {
  require(o.axis >= 0 && o.axis <= 2, "lod.axis", std::to_string(o.axis) + " is not an axis (0 = x, 1 = y, 2 = z)");
  for (double s : o.sigmas) require(std::isfinite(s) && s > 0, "lod.sigmas", text(s) + " is not a positive width");
  for (std::size_t i = 1; i < o.sigmas.size(); ++i) require(o.sigmas[i] > o.sigmas[i - 1], "lod.sigmas", "widths must rise");
  require(o.scales >= 2 && o.scales <= 40, "lod.scales", std::to_string(o.scales) + " is outside 2..40");
  require(std::isfinite(o.windowSigmas) && o.windowSigmas > 0, "lod.windowSigmas", text(o.windowSigmas) + " is not positive");
  for (std::size_t i = 0; i < o.targets.size(); ++i) {
    require(o.targets[i] > 0 && o.targets[i] < 1, "lod.targets", text(o.targets[i]) + " is not a fraction between 0 and 1");
    require(i == 0 || o.targets[i] < o.targets[i - 1], "lod.targets", "fractions must descend");
  }
  require(std::isfinite(o.maxError) && o.maxError > 0 && o.maxError <= 1, "lod.maxError", text(o.maxError) + " is outside (0, 1] of the diagonal");
  require(o.errorSamples >= 100 && o.errorSamples <= 10'000'000, "lod.errorSamples", std::to_string(o.errorSamples) + " is outside 100..10000000");
  require(o.threads >= 0, "lod.threads", "negative");
}

void check_tiles(const TileOptions& o) {
  require(o.grid.tileSize >= 0 && o.grid.tileSize % 16 == 0, "tiles.grid.tileSize", std::to_string(o.grid.tileSize) + " is not a multiple of 16");
  require(o.grid.columns >= 0 && o.grid.rows >= 0 && o.grid.columns <= 16 && o.grid.rows <= 16 && (o.grid.columns > 0) == (o.grid.rows > 0),
          "tiles.grid", std::to_string(o.grid.columns) + "x" + std::to_string(o.grid.rows) + " is not a grid of 1x1 to 16x16 tiles");
  const std::vector<int> ladder = quality_ladder(o);
  require(ladder.size() <= 100, "tiles.ladder", "more than 100 qualities");
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    require(ladder[i] >= 1 && ladder[i] <= 100, "tiles.ladder", "quality " + std::to_string(ladder[i]) + " is outside 1..100");
    require(i == 0 || ladder[i] > ladder[i - 1], "tiles.ladder", "qualities must ascend strictly");
  }
  require(o.qualityLow <= o.qualityHigh, "tiles.qualityRange", "the low bound " + std::to_string(o.qualityLow) + " is above the high one " + std::to_string(o.qualityHigh));
  for (int q : {o.qualityLow, o.qualityHigh})
    require(std::find(ladder.begin(), ladder.end(), q) != ladder.end(), "tiles.qualityRange", "bound " + std::to_string(q) + " is not on the ladder");
  require(o.quality >= o.qualityLow && o.quality <= o.qualityHigh, "tiles.quality",
          std::to_string(o.quality) + " is outside the quality range " + std::to_string(o.qualityLow) + ".." + std::to_string(o.qualityHigh));
  require(o.qualityStep >= 0 && o.qualityStep <= 50, "tiles.qualityStep", std::to_string(o.qualityStep) + " is outside 0..50");
  require(o.deltaQ < 0 || (std::isfinite(o.deltaQ) && o.deltaQ <= 100), "tiles.deltaQ", text(o.deltaQ) + " is outside 0..100");
  require(std::isfinite(o.gammaStep) && o.gammaStep > 0, "tiles.gammaStep", text(o.gammaStep) + " is not positive");
  require(std::isfinite(o.gammaFirst), "tiles.gammaFirst", "not a number");
  require(o.gammaCount >= 2 && o.gammaCount <= 10001, "tiles.gammaCount", std::to_string(o.gammaCount) + " is outside 2..10001");
  require(o.lambdaCount >= 2 && o.lambdaCount <= 10001, "tiles.lambdaCount", std::to_string(o.lambdaCount) + " is outside 2..10001");
  require(o.fallbackSize >= 16 && o.fallbackSize <= 16384, "tiles.fallbackSize", std::to_string(o.fallbackSize) + " is outside 16..16384");
  require(o.mapSize == 0 || (o.mapSize >= 16 && o.mapSize <= 16384), "tiles.mapSize", std::to_string(o.mapSize) + " is neither 0 (no maps) nor inside 16..16384");
  require(o.fallbackQuality >= 1 && o.fallbackQuality <= 100, "tiles.fallbackQuality", std::to_string(o.fallbackQuality) + " is outside 1..100");
  require(o.separateFiles || o.packs, "tiles.separateFiles", "neither tile files nor packs: the tiles would be stored nowhere");
  require(o.threads >= 0, "tiles.threads", "negative");
}

}  // namespace

void check_convert_options(const ConvertOptions& o) {
  require(!o.input.empty(), "input", "no scan named");
  require(!o.outputDir.empty(), "outputDir", "no output folder named");
  require(o.fallbackLevel >= 0, "fallbackLevel", std::to_string(o.fallbackLevel) + " is negative (0 is the coarsest level)");
  require(o.read.maxFileBytes > 0, "read.maxFileBytes", "zero");
  require(o.read.imageLimits.maxSide > 0 && o.read.imageLimits.maxPixels > 0, "read.imageLimits", "zero");
  check_lod(o.lod);
  check_tiles(o.tiles);
}

}  // namespace texmesh
