#include "tile_fetcher.h"

#include "texmesh/jpeg_codec.h"

namespace texmesh {

TileFetcher::TileFetcher(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, bool decode)
    : transport_(transport), ext_(ext), tables_(tables), decode_(decode) {
  for (std::size_t t = 0; t < ext.textures.size(); ++t) offsets_.push_back(pack_offsets(ext.textures[t], tables[t]));
}

FetchedTile TileFetcher::fetch(int texture, std::uint32_t tile, std::size_t q, double deadline, bool avoid_pack) {
  const TiledTexture& tex = ext_.textures[std::size_t(texture)];
  const int quality = tex.qualities[q];
  FetchedTile out;
  out.rect = tile_rect(tex, tile);
  auto failed = [&](const FetchResult& r, const std::string& what) {
    out.fault = what + ": " + r.error;
    out.timedOut = r.error.rfind("timed out", 0) == 0;
    out.interrupted = r.error == "interrupted";
    return out;
  };

  const auto key = std::make_pair(texture, q);
  if (!jpeg_tables_.contains(key)) {
    FetchResult r = transport_.fetch(expand_uri_template(tex.jpegTablesUri, quality), std::nullopt, deadline, 0);
    if (!r.ok) return failed(r, "tables");
    out.bytesReceived += r.bytes.size();
    jpeg_tables_[key] = std::move(r.bytes);
  }

  const std::uint64_t expected = tables_[std::size_t(texture)].size(q, tile, tex.tileCount());
  FetchResult r;
  const bool from_pack = !tex.packUri.empty() && !packs_refused_ && !avoid_pack;
  if (from_pack) {
    const std::uint64_t offset = offsets_[std::size_t(texture)][q][tile];
    r = transport_.fetch(expand_uri_template(tex.packUri, quality), ByteRange{offset, expected}, deadline);
    if (!r.ok && !r.rangeHonoured) packs_refused_ = true;  // from now on, and for this tile too: its own file
  }
  if (!from_pack || (!r.ok && packs_refused_ && !r.rangeHonoured)) {
    if (tex.tileUri.empty()) {  // a packed-only bundle needs a host with Range support
      out.fault = "the server refuses Range requests and the bundle has no tile files";
      return out;
    }
    r = transport_.fetch(expand_uri_template(tex.tileUri, quality, out.rect.column, out.rect.row), std::nullopt, deadline, expected);
  }
  if (!r.ok) return failed(r, from_pack && !packs_refused_ ? "pack range" : "tile file");
  out.bytesReceived += r.bytes.size();
  if (r.bytes.size() != expected) {
    out.fault = "tile is " + std::to_string(r.bytes.size()) + " bytes, the tables say " + std::to_string(expected);
    return out;
  }
  if (!decode_) return out;
  try {
    int w = 0, h = 0;
    out.rgb = decode_jpeg(splice_jpeg_tables(jpeg_tables_[key], r.bytes), 3, w, h, std::uint64_t(out.rect.width) * out.rect.height);
    if (std::uint32_t(w) != out.rect.width || std::uint32_t(h) != out.rect.height) {
      out.rgb.clear();
      out.fault = "tile decodes as " + std::to_string(w) + "x" + std::to_string(h) + ", not " + std::to_string(out.rect.width) + "x" + std::to_string(out.rect.height);
    }
  } catch (const std::exception& e) {
    out.rgb.clear();
    out.fault = std::string("corrupt tile: ") + e.what();
  }
  return out;
}

}  // namespace texmesh
