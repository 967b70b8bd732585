// Options of the texture half of a bundle: the fragment map, the quality ladder and rule, the core's
// fallback texture, previews.
#pragma once

#include <cstdint>
#include <vector>

namespace texmesh {

struct TileGridRequest {
  int columns = 0, rows = 0;  // a grid of columns x rows tiles, 1..16 each; 0 = automatic
  int tileSize = 0;           // texels a side, a multiple of 16; 0 = automatic (wins over columns/rows)
};

struct TileOptions {
  TileGridRequest grid;
  std::vector<int> ladder;   // ascending qualities; empty = 10, 15, ..., 100
  int quality = 80;          // Q of the finest level
  int qualityStep = 5;       // Q drops by this much per coarser level
  int qualityLow = 40, qualityHigh = 100;  // bounds of every tile's quality
  double deltaQ = -1;        // eq. 5's dQ; negative = qualityHigh - qualityLow
  double gammaFirst = -1, gammaStep = 0.02;
  std::uint32_t gammaCount = 151;  // Gamma from -1 to 2: every tile at either bound is representable
  bool surfaceWeights = true;       // distortions weight texels by the surface they cover (else 1 each)
  std::uint32_t lambdaCount = 96;  // rows of the rate-distortion grid, at most
  int fallbackSize = 1024;   // longer side of the core's JPEG
  int fallbackQuality = 75;
  int mapSize = 256;         // longer side of the core's other material maps (normal, occlusion, ...); 0 leaves them out
  bool dropAlpha = false;    // drop alpha even where the UVs reach transparent texels
  bool previews = false;     // write previews/<stem>_density_L<k>.png and _quality_L<k>.png
  bool separateFiles = true, packs = true;
  bool progressive = false;  // also the tiles as one stream of progressive JPEG scans (spec, ProgressiveTiles)
  int threads = 0;
};

}  // namespace texmesh
