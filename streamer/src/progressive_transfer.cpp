#include "progressive_transfer.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "texmesh/jpeg_codec.h"
#include "texmesh/progressive_tile.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/user_error.h"
#include "texture_canvas.h"

namespace texmesh {
namespace {

constexpr double kFirstBackoff = 0.1;  // a failed request is tried again after this long, doubled each time

// One texture's stream, as far as it has come.
struct StreamState {
  const TiledTexture* tex = nullptr;
  const ProgressiveTables* tables = nullptr;
  std::vector<StreamStepPlace> steps;                 // per step: its data's place in the file and its gain
  std::vector<std::uint8_t> header;                   // empty until the first run brought it
  std::size_t next = 0;                               // the first step not held
  std::vector<std::vector<std::uint8_t>> data;        // per tile: its scans' data, first scan first
  std::vector<std::uint32_t> scans;                   // per tile: scans held
  std::vector<bool> broken;                           // per tile: its bytes did not decode (it keeps what it showed)

  std::size_t stepCount() const { return steps.size(); }
  double gain(std::size_t i) const { return steps[i].gain; }
};

StreamState start_stream(const TiledTexture& tex, const TileTables& tables) {
  StreamState s;
  s.tex = &tex;
  s.tables = &*tables.progressive;
  s.steps = progressive_step_places(*tex.progressive, *s.tables, tables.rd->fallbackDistortions);
  const std::size_t tiles = tex.tileCount();
  s.data.resize(tiles);
  s.scans.assign(tiles, 0);
  s.broken.assign(tiles, false);
  return s;
}

// Whether every strip's shared bytes lie in the header that came.
bool header_holds_strips(const StreamState& s) {
  auto inside = [&](const ByteRange& r) { return r.offset <= s.header.size() && r.length <= s.header.size() - r.offset; };
  for (const StreamStrip& strip : s.tex->progressive->strips) {
    if (!inside(strip.frame) || strip.scanMarkers.size() < s.tex->progressive->scans) return false;
    for (const ByteRange& r : strip.scanMarkers)
      if (!inside(r)) return false;
  }
  return true;
}

}  // namespace

TextureTransfer transfer_progressive(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level,
                                     const TextureTransferOptions& o, std::vector<TextureCanvas>* canvases, Progress& progress) {
  TextureTransfer out;
  out.plan = plan_tiles(ext, tables, level, o.T0, o.beta0);
  std::vector<StreamState> streams;
  std::size_t total_steps = 0;
  for (std::size_t t = 0; t < ext.textures.size(); ++t) {
    streams.push_back(start_stream(ext.textures[t], tables[t]));
    total_steps += streams.back().stepCount();
  }
  const double start = transport.now();
  const double deadline = std::min(start + o.T0, o.hardDeadline);
  LinkModel link(o.beta0, 8);
  JpegDecoder decoder;
  std::vector<TileEvent> events;
  std::size_t held = 0, failures = 0;
  bool plain = false;  // the host ignores Range: plain requests for the whole file from now on
  bool done = false;   // a plain request brought what it could
  try {
    progress.begin("texture stream", total_steps);
  } catch (const Cancelled&) {
    out.interrupted = true;
  }
  while (!out.interrupted && !done) {
    if (o.cancelled && o.cancelled()) {
      out.interrupted = true;
      break;
    }
    const double now = transport.now();
    if (now >= deadline) break;
    // The texture whose next step gains the most per byte; its run ends where another's would gain more.
    std::size_t which = streams.size();
    for (std::size_t t = 0; t < streams.size(); ++t)
      if (streams[t].next < streams[t].stepCount() && (which == streams.size() || streams[t].gain(streams[t].next) > streams[which].gain(streams[which].next))) which = t;
    if (which == streams.size() || (o.stepLimit && held >= *o.stepLimit)) break;  // every stream has come whole, or the steps asked for
    StreamState& s = streams[which];
    double rival = -INFINITY;
    for (std::size_t t = 0; t < streams.size(); ++t)
      if (t != which && streams[t].next < streams[t].stepCount()) rival = std::max(rival, streams[t].gain(streams[t].next));
    // A run long against its request's overhead (a slow round trip makes runs longer), never past the time left.
    const double budget = link.affordable(std::min(deadline - now, std::max(kStreamRunSeconds, 4 * link.overhead())));
    std::size_t end = s.next;
    std::uint64_t run_bytes = 0;
    const std::size_t last = o.stepLimit ? std::min(s.stepCount(), s.next + (*o.stepLimit - held)) : s.stepCount();
    while (end < last && (end == s.next || (double(run_bytes + s.steps[end].bytes) <= budget && s.gain(end) >= rival))) run_bytes += s.steps[end++].bytes;
    const std::uint64_t from = s.header.empty() ? 0 : s.steps[s.next].offset;
    const std::uint64_t to = s.steps[end - 1].offset + s.steps[end - 1].bytes;
    const ProgressiveTiles& p = *s.tex->progressive;
    const double estimate = link.seconds(double(to - from), 1);
    FetchResult r;
    double spent = 0;
    if (!plain) {
      r = transport.fetch(p.uri, ByteRange{from, to - from}, deadline, 0, false);
      if (!r.ok && !r.rangeHonoured) out.packsRefused = plain = true, spent = r.seconds;
    }
    std::uint64_t got_from = from;
    if (plain) {  // the whole file, kept as far as it comes
      r = transport.fetch(p.uri, std::nullopt, deadline, p.byteLength, false);
      r.seconds += spent;
      got_from = 0;
    }
    const std::vector<std::uint8_t>& got = r.ok ? r.bytes : r.cutShort;
    out.wireBytes += got.size();
    const double run_start = now - start, run_seconds = r.seconds;
    if (got.empty()) {
      TileEvent e;
      e.order = events.size();
      e.texture = int(which);
      e.tile = s.tables->steps[2 * s.next];
      e.start = run_start;
      e.est = estimate;
      e.act = run_seconds;
      e.deltaT = e.est - e.act;
      const bool timed_out = r.error.rfind("timed out", 0) == 0;
      e.cancelled = timed_out;
      e.fault = r.error == "interrupted" ? "interrupted" : timed_out ? "cancelled at the deadline" : "stream: " + r.error;
      events.push_back(e);
      if (r.error == "interrupted") out.interrupted = true;
      if (timed_out || out.interrupted || ++failures >= std::size_t(kMaxTileAttempts)) break;
      progress.notice("texture " + std::to_string(which) + "'s stream: " + r.error);
      if (transport.now() + kFirstBackoff * double(1 << (failures - 1)) >= deadline) break;
      transport.wait(kFirstBackoff * double(1 << (failures - 1)));
      continue;
    }
    link.add(got.size(), run_seconds);
    // The header (with the first run), then every whole step the bytes hold.
    std::uint64_t at = got_from;
    if (s.header.empty()) {
      if (got.size() < p.headerLength) break;  // not even the header came by the deadline
      s.header.assign(got.begin(), got.begin() + std::ptrdiff_t(p.headerLength));
      at = p.headerLength;
      if (!header_holds_strips(s)) {
        out.problems.push_back("texture " + std::to_string(which) + "'s stream: the strips' bytes lie outside its header");
        break;
      }
    }
    std::map<std::uint32_t, bool> reached;  // tiles to decode afresh
    const std::size_t first = s.next, first_event = events.size();
    while (s.next < s.stepCount() && s.steps[s.next].offset >= at && s.steps[s.next].offset + s.steps[s.next].bytes <= got_from + got.size()) {
      const std::size_t i = s.next++;
      const std::uint32_t tile = s.tables->steps[2 * i];
      const auto begin = got.begin() + std::ptrdiff_t(s.steps[i].offset - got_from);
      s.data[tile].insert(s.data[tile].end(), begin, begin + std::ptrdiff_t(s.steps[i].bytes));
      TileEvent e;
      e.order = events.size();
      e.texture = int(which);
      e.tile = tile;
      e.scans = s.tables->steps[2 * i + 1];
      e.bytes = s.steps[i].bytes;
      // The answer's bytes came in order over the run's time: each step when its bytes did.
      const double size = double(std::max<std::size_t>(1, got.size())), share = double(s.steps[i].bytes) / size;
      e.start = run_start + run_seconds * double(s.steps[i].offset - got_from) / size;
      e.est = estimate * share;
      e.act = run_seconds * share;
      e.deltaT = e.est - e.act;
      e.upgrade = s.scans[tile] > 0;
      events.push_back(e);
      s.scans[tile] = e.scans;
      reached[tile] = true;
    }
    held += s.next - first;
    for (const auto& [tile, unused] : reached) {
      if (!canvases || s.broken[tile]) continue;
      const TileRect rect = tile_rect(*s.tex, tile);
      std::vector<std::span<const std::uint8_t>> tile_scans;
      std::uint64_t offset = 0;
      for (std::uint32_t k = 0; k < s.scans[tile]; ++k) {
        const std::uint32_t size = s.tables->scanSizes[std::size_t(tile) * p.scans + k];
        tile_scans.push_back(std::span<const std::uint8_t>(s.data[tile]).subspan(std::size_t(offset), size));
        offset += size;
      }
      try {
        int w = 0, h = 0;
        const auto& rgb = decoder.decode(progressive_tile_jpeg(s.header, p.strips[s.tables->tileStrips[tile]], tile_scans), 3, w, h,
                                         std::uint64_t(rect.width) * rect.height);
        if (std::uint32_t(w) != rect.width || std::uint32_t(h) != rect.height)
          throw std::runtime_error("decodes as " + std::to_string(w) + "x" + std::to_string(h) + ", not " + std::to_string(rect.width) + "x" + std::to_string(rect.height));
        (*canvases)[which].paste(int(rect.x0), int(rect.y0), int(rect.width), int(rect.height), rgb);
      } catch (const std::exception& e) {
        s.broken[tile] = true;
        ++out.corruptTiles;
        for (std::size_t k = first_event; k < events.size(); ++k)  // its steps of this run did not arrive as a picture
          if (events[k].tile == tile && events[k].texture == int(which)) events[k].fault = std::string("corrupt: ") + e.what();
        out.problems.push_back("tile " + std::to_string(tile) + " of texture " + std::to_string(which) + " after " + std::to_string(s.scans[tile]) +
                               " scans: " + e.what() + " (it keeps what it showed)");
      }
    }
    try {
      progress.advance(held);
    } catch (const Cancelled&) {  // the user's stop ends the loop; what arrived is kept
      out.interrupted = true;
    }
    done = plain;
    if (!r.ok) {  // cut short: the deadline, the user or the source ended it; a step begun is lost
      TileEvent e;
      e.order = events.size();
      e.texture = int(which);
      e.tile = s.next < s.stepCount() ? s.tables->steps[2 * s.next] : 0;
      e.bytes = got_from + got.size() - (s.next < s.stepCount() ? s.steps[s.next].offset : got_from + got.size());
      e.start = run_start + run_seconds * double(got.size() - e.bytes) / double(got.size());
      e.act = run_seconds * double(e.bytes) / double(got.size());
      e.est = estimate * double(e.bytes) / double(to - from);
      e.deltaT = e.est - e.act;
      e.cancelled = true;
      e.fault = r.error == "interrupted" ? "interrupted" : "cancelled at the deadline";
      events.push_back(e);
      if (r.error == "interrupted") out.interrupted = true;
      break;
    }
  }
  try {
    progress.end();
  } catch (const Cancelled&) {
    out.interrupted = true;
  }
  out.outcome = summarize_stream(out.plan, tables, std::move(events), o.T0);
  return out;
}

}  // namespace texmesh
