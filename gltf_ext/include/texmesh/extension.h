// The TEXMESH_adaptive_streaming extension as plain data (spec/README.md), and its JSON form through
// tinygltf values. Binary tables are referenced by buffer view index; see tables.h for their layout.
#pragma once

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace texmesh {

inline constexpr const char* kExtensionName = "TEXMESH_adaptive_streaming";
// A level holds at most this many primitives, one per material (spec/schema/level.schema.json).
inline constexpr std::size_t kMaxLevelPrimitives = 4096;
inline constexpr int kExtensionVersion = 1;

struct GeometricError {
  double max = 0;  // model units
  double rms = 0;
};

struct LevelPrimitive {
  int material = -1;  // glTF material index, as in the core primitive at the same position
  int indices = -1;   // accessor: triangle indices into the rank-ordered vertex array
};

struct Level {
  int scale = 0;         // scale-space index i of this level (0 = the original surface)
  double sigma = 0;      // that scale's Gaussian standard deviation, model units
  std::uint32_t vertexCount = 0;    // the level uses vertices [0, vertexCount)
  std::uint32_t triangleCount = 0;  // summed over primitives
  std::uint32_t featurePointCount = 0;
  GeometricError error;
  // Accessors of this level's new vertices [previous level's vertexCount, vertexCount), per attribute.
  std::map<std::string, int> vertices;
  std::vector<LevelPrimitive> primitives;
};

// Where the Gamma table of one scale lives and which Gamma values it covers.
struct GammaTable {
  double first = 0;
  double step = 0.02;
  std::uint32_t count = 0;
  int totalSizes = -1;  // buffer view: uint64[count], D_i(Gamma) in bytes
  int qualities = -1;   // buffer view: uint8[count][tiles], ladder index of each tile's quality
};

struct TileScale {
  int defaultQuality = 80;                  // Q_i
  std::array<int, 2> qualityRange{40, 100};  // bounds of q_i, both ladder entries
  double deltaQ = 60;                        // dQ_i of eq. 5
  double meanEta = 0;                        // the mean of eta_i over the tiles (the paper's default Gamma)
  std::uint32_t featurePoints = 0;           // feature points of the scale mapped into the texture
  int featureCounts = -1;                    // buffer view: uint32[tiles], f_i(x, y)
  GammaTable gamma;
};

// How much each tile at each ladder quality costs the picture, and the equal-slope (rate-distortion)
// allocation at each slope lambda of a grid: the client's alternative to the Gamma tables.
struct LambdaTable {
  std::uint32_t count = 0;
  int values = -1;      // buffer view: float64[count], lambda_g, strictly increasing
  int totalSizes = -1;  // buffer view: uint64[count], bytes of the used tiles at row g's qualities
  int qualities = -1;   // buffer view: uint8[count][tiles], ladder index of each tile at lambda_g
};

struct RateDistortion {
  std::string weighting = "surface";  // "surface": texels weighted by the model surface they cover; "texel": 1 each
  std::uint64_t coveredTexels = 0;    // texels the UVs reach; the weights sum to it
  int mipLevels = 1;                  // mip levels the distortions count (1: full resolution only)
  int distortions = -1;               // buffer view: float32[qualities][tiles], weighted squared error
  int fallbackDistortions = -1;       // buffer view: float32[tiles], the same for the fallback image scaled up
  LambdaTable lambda;
};

// A byte range of a file.
struct ByteRange {
  std::uint64_t offset = 0, length = 0;
};

// What the tiles of one strip of the progressive stream share (spec, Progressive): ranges of the
// stream file's header.
struct StreamStrip {
  ByteRange frame;                     // SOI through SOF2, the height one tile's
  std::vector<ByteRange> scanMarkers;  // per scan: the markers before its data (DHT, DRI, SOS)
};

// Every used tile as a progressive JPEG, all their scans in one file in the order that gains the most
// per byte first: a client reading it from the start holds the best texture those bytes give, at any cut.
struct ProgressiveTiles {
  std::string uri;                // the stream file
  std::uint64_t byteLength = 0;   // of the file
  std::uint64_t headerLength = 0;  // the strips' shared bytes at its start; the steps' data follows
  std::uint32_t scans = 0;        // scans of every tile's full stream
  std::uint32_t stepCount = 0;
  std::vector<StreamStrip> strips;
  int tileStrips = -1;       // buffer view: uint8[tiles], each used tile's strip, 255 for unused ones
  int scanSizes = -1;        // buffer view: uint32[tiles][scans], bytes of each tile's data in each scan
  int steps = -1;            // buffer view: uint16[stepCount][2], the tile and its scan count after the step
  int stepDistortions = -1;  // buffer view: float32[stepCount], the tile's weighted squared error after it
};

struct TiledTexture {
  int texture = -1;  // the glTF texture whose image is the fallback
  std::uint32_t width = 0, height = 0;          // full-resolution size in texels
  std::uint32_t tileWidth = 0, tileHeight = 0;  // multiples of 16
  std::uint32_t columns = 0, rows = 0;          // at most 16 each
  std::vector<int> qualities;                   // the ladder, strictly ascending, 1..100
  std::string tileUri;        // template with {q}, {x}, {y}; empty when tiles are only packed
  std::string jpegTablesUri;  // template with {q}
  std::string packUri;        // template with {q}; empty when tiles are not packed
  int sizes = -1;             // buffer view: uint32[qualities][tiles], bytes as transferred
  int usedTiles = -1;         // buffer view: uint8[tiles], 1 when some triangle's UVs reach the tile
  std::vector<TileScale> scales;  // one per level, same order
  std::optional<RateDistortion> rateDistortion;
  std::optional<ProgressiveTiles> progressive;  // needs rateDistortion (its fallback distortions)

  std::uint32_t tileCount() const { return columns * rows; }
};

struct StreamingExtension {
  int version = kExtensionVersion;
  int mesh = 0;
  int fallbackLevel = 0;
  std::vector<Level> levels;  // coarsest first
  std::vector<TiledTexture> textures;
  int tables = -1;  // buffer holding the binary tables
};

// The extension object as the spec lays it out (members in the schema's names, optional ones left out
// at their defaults). Does not check the rules; validate_bundle does.
tinygltf::Value to_value(const StreamingExtension& ext);

// Reads the extension object; throws UserError "<json pointer>: <reason>" (pointer relative to the
// glTF root) for a missing member, a wrong type or an out-of-range number.
StreamingExtension extension_from_value(const tinygltf::Value& value);

// The extension of a loaded model, read as extension_from_value does; throws UserError when the model
// does not carry it.
StreamingExtension read_extension(const tinygltf::Model& model);
// Whether the model's root carries TEXMESH_adaptive_streaming (whatever its contents).
bool has_extension(const tinygltf::Model& model);

// Adds or replaces the extension on a model and lists it in extensionsUsed.
void write_extension(tinygltf::Model& model, const StreamingExtension& ext);

}  // namespace texmesh
