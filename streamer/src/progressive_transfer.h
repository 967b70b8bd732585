// The client of the progressive stream (spec/README.md, "ProgressiveTiles"): the texture loop of the
// `progressive` policy. The stream file is already in the order that gains the most per byte, so the
// client has nothing to choose, only how much to ask for: runs of whole steps, each sized to about
// kStreamRunSeconds of the link as measured so far (longer where a request's overhead is more than a
// quarter of that; the first run with the file's header), from the start of the file until the deadline.
// The run the deadline cuts short keeps the whole steps that came. After each run the tiles it reached
// are decoded afresh from all the scans they hold. A host that ignores Range requests gets plain
// requests for the whole file instead, the first that brings bytes kept as far as it came (cut at the
// deadline the same way). A failed request is tried again, kMaxTileAttempts in all.
#pragma once

#include <vector>

#include "texmesh/texture_transfer.h"

namespace texmesh {

// Link time each request of the stream is sized to: long against a request's overhead, short enough that
// the tiles show (and are decoded) as the stream goes.
inline constexpr double kStreamRunSeconds = 0.5;

// Every texture must have progressive tiles and `tables[t].progressive` read.
TextureTransfer transfer_progressive(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level,
                                     const TextureTransferOptions& options, std::vector<TextureCanvas>* canvases, Progress& progress);

}  // namespace texmesh
