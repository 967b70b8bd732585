// The bounds every reader of a bundle holds (validate, inspect, extract, stream, the converter's
// read-back), checked on what a file declares before anything is allocated for it. The converter writes
// nothing beyond them, so a bundle it made is always read; a file beyond them is refused with one line.
#pragma once

#include <cstddef>
#include <cstdint>

namespace texmesh {

// JSON parsers (nlohmann's, tinygltf's) recurse per level; glTF nests a few levels, extras a few more.
inline constexpr std::size_t kMaxJsonDepth = 256;
// A core's JSON: the extension's tables of a 4096-material scan stay far below it.
inline constexpr std::uint64_t kMaxJsonBytes = std::uint64_t(64) << 20;
// All buffers one glTF file declares, together: a reader may hold every one (the client holds each
// level it could refine to). The converter's largest input (a 4 GiB OBJ) needs about half of it.
inline constexpr std::uint64_t kMaxBufferBytes = std::uint64_t(4) << 30;
// One tiled texture, and all of a bundle's together: the client keeps an RGB canvas of each (3 bytes a
// texel, so at most 3 GiB). The converter's own limit for one source image is kMaxTexturePixels.
inline constexpr std::uint64_t kMaxTexturePixels = std::uint64_t(1) << 28;
inline constexpr std::uint64_t kMaxBundleTexels = std::uint64_t(1) << 30;
inline constexpr std::size_t kMaxTiledTextures = 256;

}  // namespace texmesh
