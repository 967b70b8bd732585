// Fetches one tile at one quality and makes pixels of it: the quality's shared JPEG tables (once per
// quality), the tile's bytes from its pack by Range request or from its own file, a size check against
// the tables, the splice, the decode and a check of its dimensions. Any failure is a fault string, never
// an exception: the session reports it and the scheduler decides whether to try again.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/tile_tables.h"
#include "texmesh/transport.h"

namespace texmesh {

struct FetchedTile {
  std::string fault;               // empty on success
  bool timedOut = false;           // the deadline passed before the tile arrived
  bool interrupted = false;        // the user asked to stop while it was on its way
  TileRect rect;
  std::vector<std::uint8_t> rgb;   // rect.width * rect.height * 3
  std::uint64_t bytesReceived = 0; // tile and (first use of a quality) tables, as they crossed the link
};

class TileFetcher {
 public:
  // `decode`: false checks each tile's size but makes no pixels (simulation).
  TileFetcher(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, bool decode);
  // `deadline` on the transport's clock. `avoid_pack` after the tile has already failed once from its pack.
  FetchedTile fetch(int texture, std::uint32_t tile, std::size_t quality_index, double deadline, bool avoid_pack);
  bool packsRefused() const { return packs_refused_; }

 private:
  Transport& transport_;
  const StreamingExtension& ext_;
  const std::vector<TileTables>& tables_;
  std::vector<std::vector<std::vector<std::uint64_t>>> offsets_;  // [texture][quality][tile + 1]
  std::map<std::pair<int, std::size_t>, std::vector<std::uint8_t>> jpeg_tables_;
  bool decode_;
  bool packs_refused_ = false;  // the server answered a Range request with the whole file
};

}  // namespace texmesh
