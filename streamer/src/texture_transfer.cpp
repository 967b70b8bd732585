#include "texmesh/texture_transfer.h"

#include <algorithm>
#include <cmath>

#include "progressive_transfer.h"
#include "texmesh/user_error.h"
#include "texture_canvas.h"
#include "tile_fetcher.h"

namespace texmesh {

bool streams_ready(const StreamingExtension& ext, const std::vector<TileTables>& tables) {
  if (ext.textures.empty() || tables.size() != ext.textures.size()) return false;
  for (std::size_t t = 0; t < ext.textures.size(); ++t)
    if (!ext.textures[t].progressive || !tables[t].progressive || !tables[t].rd) return false;
  return true;
}

TextureTransfer transfer_texture(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level,
                                 const TextureTransferOptions& o, std::vector<TextureCanvas>* canvases, Progress& progress) {
  if (o.policy == SchedulePolicy::Progressive && !o.recorded && streams_ready(ext, tables)) return transfer_progressive(transport, ext, tables, level, o, canvases, progress);
  TextureTransfer out;
  out.plan = plan_tiles(ext, tables, level, o.T0, o.beta0);
  const TilePlan& plan = out.plan;
  auto scheduler = o.recorded ? make_recorded_scheduler(plan, *o.recorded, out.problems) : make_scheduler(o.policy, plan, o.baseShare);
  TileFetcher fetcher(transport, ext, tables, canvases != nullptr);
  std::vector<TileEvent> events;
  std::vector<int> quality(plan.items.size(), -1);
  std::vector<bool> pack_failed(plan.items.size(), false);
  const double start = transport.now();
  const std::size_t max_requests = plan.items.size() * 8 + 16;  // no policy needs more
  try {
    progress.begin("texture tiles", plan.items.size());
  } catch (const Cancelled&) {
    out.interrupted = true;
  }
  std::size_t delivered = 0;
  while (!out.interrupted && events.size() < max_requests) {
    if (o.cancelled && o.cancelled()) {
      out.interrupted = true;
      break;
    }
    const double elapsed = transport.now() - start;
    if (start + elapsed >= o.hardDeadline) break;
    const auto request = scheduler->next(elapsed);
    if (!request) break;
    const TileItem& item = plan.items[request->item];
    TileEvent e = start_event(plan, *request, events.size(), elapsed);
    const double cancel_at = std::min(start + request->cancelAt, o.hardDeadline);
    FetchedTile got = fetcher.fetch(item.texture, item.tile, request->quality, cancel_at, pack_failed[request->item]);
    e.act = transport.now() - start - elapsed;
    e.deltaT = e.est - e.act;
    out.wireBytes += got.bytesReceived;
    if (got.fault.empty()) {
      if (canvases) {
        const TileRect& r = got.rect;
        (*canvases)[std::size_t(item.texture)].paste(int(r.x0), int(r.y0), int(r.width), int(r.height), got.rgb);
      }
      quality[request->item] = std::max(quality[request->item], e.quality);
      events.push_back(e);
      scheduler->completed(*request, e.act);
      if (!request->upgrade) {
        try {
          progress.advance(++delivered);
        } catch (const Cancelled&) {  // the user's stop ends the loop; what arrived is kept
          out.interrupted = true;
          break;
        }
      }
      continue;
    }
    e.cancelled = got.timedOut && std::isfinite(cancel_at);
    e.fault = got.interrupted ? "interrupted" : e.cancelled ? "cancelled at the deadline" : got.fault;
    pack_failed[request->item] = true;
    if (!e.cancelled && !got.interrupted)
      progress.notice("tile " + std::to_string(item.tile) + " of texture " + std::to_string(item.texture) + ": " + got.fault);
    events.push_back(e);
    scheduler->failed(*request, e.act);
  }
  try {
    progress.end();
  } catch (const Cancelled&) {
    out.interrupted = true;
  }
  out.packsRefused = fetcher.packsRefused();
  out.outcome = summarize_transfer(plan, std::move(events), quality, o.T0);
  return out;
}

}  // namespace texmesh
