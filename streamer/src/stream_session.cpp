#include "texmesh/stream_session.h"

#include <algorithm>
#include <cmath>

#include "bundle_fetch.h"
#include "stream_report.h"
#include "texmesh/accessor_data.h"
#include "texmesh/level_export.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"
#include "texture_canvas.h"
#include "tile_fetcher.h"

namespace texmesh {
namespace {

struct MeshPhase {
  std::map<std::string, std::vector<std::uint8_t>> fetched;  // uri -> bytes
  std::uint64_t bytes = 0;
  nlohmann::json requests = nlohmann::json::array();
};

// A mesh-phase file: without it there is nothing to show, so it is retried and then an error.
void fetch_required(Transport& transport, const std::string& uri, MeshPhase& phase) {
  std::string last;
  for (int attempt = 0; attempt < kMaxTileAttempts; ++attempt) {
    FetchResult r = transport.fetch(uri, std::nullopt);
    nlohmann::json req{{"uri", uri}, {"seconds", r.seconds}};
    if (r.ok) {
      req["bytes"] = r.bytes.size();
      phase.requests.push_back(req);
      phase.bytes += r.bytes.size();
      phase.fetched[uri] = std::move(r.bytes);
      return;
    }
    req["fault"] = r.error;
    phase.requests.push_back(req);
    last = r.error;
  }
  throw UserError(transport.location(uri) + ": cannot fetch (" + last + ")");
}

std::vector<std::string> image_uris(const CoreDocument& core) {
  std::vector<std::string> out;
  if (core.doc.contains("images"))
    for (const auto& img : core.doc["images"])
      if (img.contains("uri") && img["uri"].is_string()) out.push_back(img["uri"].get<std::string>());
  return out;
}

std::array<double, 3> vec3(const std::vector<double>& v) {
  if (v.size() != 3) throw UserError("the core mesh's POSITION accessor has no 3-component min/max");
  return {v[0], v[1], v[2]};
}

int image_of_texture(const tinygltf::Model& m, int texture) {
  if (texture < 0 || std::size_t(texture) >= m.textures.size()) return -1;
  return m.textures[std::size_t(texture)].source;
}

struct TexturePhase {
  TilePlan plan;
  TransferOutcome outcome;
  std::vector<TextureCanvas> canvases;
  std::uint64_t wireBytes = 0;
  bool packsRefused = false;
};

TexturePhase stream_texture(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level,
                            double T0, double beta0, SchedulePolicy policy, std::vector<TextureCanvas> canvases, Progress& progress) {
  TexturePhase phase;
  phase.plan = plan_tiles(ext, tables, level, T0, beta0);
  phase.canvases = std::move(canvases);
  const TilePlan& plan = phase.plan;
  auto scheduler = make_scheduler(policy, plan);
  TileFetcher fetcher(transport, ext, tables);
  std::vector<TileEvent> events;
  std::vector<int> quality(plan.items.size(), -1);
  std::vector<bool> pack_failed(plan.items.size(), false);
  const double start = transport.now();
  const std::size_t max_requests = plan.items.size() * 8 + 16;  // no policy needs more
  progress.begin("texture tiles", plan.items.size());
  std::size_t delivered = 0;
  while (events.size() < max_requests) {
    const double elapsed = transport.now() - start;
    const auto request = scheduler->next(elapsed);
    if (!request) break;
    const TileItem& item = plan.items[request->item];
    TileEvent e = start_event(plan, *request, events.size(), elapsed);
    FetchedTile got = fetcher.fetch(item.texture, item.tile, request->quality, start + request->cancelAt, pack_failed[request->item]);
    e.act = transport.now() - start - elapsed;
    e.deltaT = e.est - e.act;
    phase.wireBytes += got.bytesReceived;
    if (got.fault.empty()) {
      const TileRect& r = got.rect;
      phase.canvases[std::size_t(item.texture)].paste(int(r.x0), int(r.y0), int(r.width), int(r.height), got.rgb);
      quality[request->item] = std::max(quality[request->item], e.quality);
      events.push_back(e);
      scheduler->completed(*request, e.act);
      if (!request->upgrade) progress.advance(++delivered);
      continue;
    }
    e.cancelled = got.timedOut && std::isfinite(request->cancelAt);
    e.fault = e.cancelled ? "cancelled at the deadline" : got.fault;
    pack_failed[request->item] = true;
    if (!e.cancelled) progress.notice("tile " + std::to_string(item.tile) + " of texture " + std::to_string(item.texture) + ": " + got.fault);
    events.push_back(e);
    scheduler->failed(*request, e.act);
  }
  progress.end();
  phase.packsRefused = fetcher.packsRefused();
  phase.outcome = summarize_transfer(plan, std::move(events), quality, T0);
  return phase;
}

}  // namespace

StreamResult stream_bundle(Transport& transport, const std::string& core_uri, const StreamOptions& o, Progress& progress) {
  if (!(o.timeLimit > 0) || !std::isfinite(o.timeLimit)) throw UserError("the time limit must be a positive number of seconds");
  if (o.bandwidth < 0 || !std::isfinite(o.bandwidth)) throw UserError("the bandwidth must be positive");
  if (o.distance && !(*o.distance > 0)) throw UserError("the viewing distance must be positive");
  const double t_start = transport.now();
  MeshPhase mesh;
  progress.begin("mesh", 0);
  const CoreDocument core = fetch_core(transport, core_uri);
  mesh.bytes += core.file.size();
  const StreamingExtension& cext = core.ext;
  if (cext.levels.empty()) throw UserError(core_uri + ": the extension lists no levels");

  const double distance = o.distance ? *o.distance : framing_distance(vec3(core.positionMin), vec3(core.positionMax), o.view);
  std::size_t level = 0;
  if (o.level) {
    if (*o.level >= cext.levels.size())
      throw UserError("level " + std::to_string(*o.level) + " does not exist: the bundle has " + std::to_string(cext.levels.size()) + " levels");
    level = *o.level;
  } else {
    level = choose_level(cext, distance, o.view);
  }

  for (int b : buffers_for_level(core, level)) fetch_required(transport, core.bufferUris[std::size_t(b)], mesh);
  for (const std::string& uri : image_uris(core)) fetch_required(transport, uri, mesh);
  const double fetch_seconds = transport.now() - t_start;  // the bytes' time alone: what beta0 is measured over
  progress.end();
  const tinygltf::Model model = parse_core(core, mesh.fetched);
  const StreamingExtension ext = read_extension(model);
  std::vector<TileTables> tables;
  for (std::size_t t = 0; t < ext.textures.size(); ++t) tables.push_back(read_tile_tables(model, ext.textures[t], t));

  std::vector<ImageBytes> images;
  for (const tinygltf::Image& img : model.images) {
    ImageBytes ib;
    if (img.bufferView >= 0) {
      const auto view = buffer_view_bytes(model, img.bufferView);
      ib.bytes.assign(view.begin(), view.end());
    } else {
      ib.bytes = mesh.fetched.at(img.uri);
    }
    ib.mimeType = image_mime_type(ib.bytes);
    if (ib.mimeType.empty()) throw UserError(core_uri + ": image '" + img.name + img.uri + "' is neither JPEG nor PNG");
    images.push_back(std::move(ib));
  }

  // The canvases start as the fallback images, so a tile that never arrives shows the coarse texture.
  // Decoding them is part of getting ready, like parsing: it counts before T0 starts.
  std::vector<TextureCanvas> canvases;
  for (const TiledTexture& t : ext.textures) {
    const int image = image_of_texture(model, t.texture);
    canvases.emplace_back(int(t.width), int(t.height), image >= 0 ? images[std::size_t(image)].bytes : std::vector<std::uint8_t>{});
  }

  StreamResult result;
  result.level = level;
  result.meshSeconds = transport.now() - t_start;
  const double T0 = o.timeLimit - result.meshSeconds;
  const double beta0 = o.bandwidth > 0 ? o.bandwidth : double(mesh.bytes) / std::max(fetch_seconds, 1e-6);
  const Level& chosen = ext.levels[level];
  nlohmann::json& report = result.report;
  report["units"] = {{"time", "seconds"}, {"bytes", "bytes"}, {"bandwidth", "bytes per second (1 KB = 1000 bytes)"}};
  report["source"] = transport.location(core_uri);
  report["policy"] = policy_name(o.policy);
  report["timeLimit"] = o.timeLimit;
  report["level"] = {{"index", level},
                     {"forced", o.level.has_value()},
                     {"distance", distance},
                     {"projectedErrorPixels", projected_error_pixels(chosen.error.max, distance, o.view)},
                     {"vertexCount", chosen.vertexCount},
                     {"triangleCount", chosen.triangleCount}};
  report["mesh"] = {{"seconds", result.meshSeconds}, {"bytes", mesh.bytes}, {"requests", mesh.requests}};
  report["beta0Source"] = o.bandwidth > 0 ? "given" : "measured in the mesh phase";

  std::uint64_t texture_wire = 0;
  double transfer_end = transport.now();
  if (T0 > 0 && !ext.textures.empty()) {
    TexturePhase phase = stream_texture(transport, ext, tables, level, T0, beta0, o.policy, std::move(canvases), progress);
    texture_wire = phase.wireBytes;
    transfer_end = transport.now();
    report["texture"] = texture_outcome_json(phase.outcome, phase.plan, ext);
    report["texture"]["wireBytes"] = phase.wireBytes;
    report["texture"]["packs"] = ext.textures.front().packUri.empty() ? "absent" : phase.packsRefused ? "range refused: tile files used" : "range requests";
    // The received model shows the assembled texture in place of each fallback.
    for (std::size_t t = 0; t < ext.textures.size(); ++t) {
      const int image = image_of_texture(model, ext.textures[t].texture);
      if (image >= 0) images[std::size_t(image)] = {phase.canvases[t].encode_jpeg(o.assembledQuality), "image/jpeg"};
    }
    result.texture = std::move(phase.outcome);
  } else {
    report["texture"] = {{"T0", T0}, {"skipped", ext.textures.empty() ? "the bundle has no tiled texture" : "the mesh took the whole time limit"}};
    result.texture.T0 = T0;
  }
  // The time limit is for the transfer; decoding and re-encoding the texture come after it, reported apart.
  const double total = transfer_end - t_start;
  report["total"] = {{"seconds", total}, {"bytes", mesh.bytes + texture_wire}, {"surplusSeconds", o.timeLimit - total},
                     {"surplusPercent", (o.timeLimit - total) / o.timeLimit * 100}, {"assemblySeconds", transport.now() - transfer_end}};
  result.received = standalone_level(model, images, level);
  return result;
}

}  // namespace texmesh
