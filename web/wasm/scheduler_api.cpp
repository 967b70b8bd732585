// The browser runtime's decisions, from the CLI's own sources: the core's reading (read_core, parse_core),
// the level choice, the tables' byte ranges, the tile plan, the policies and the report. A C interface so
// that WebAssembly can export it; web/test/scheduler_replay.cpp compiles the same file natively, so one
// test holds the browser's decisions to the CLI's.
//
// Strings cross the boundary as JSON (returned pointers stay valid until the next call on the session).
// Every call that can fail returns 0, -1 or "null" and leaves a one-line reason in tm_last_error(), which is
// empty after a call that succeeded (tm_next's "null" then means the texture is done).
#include <cstdint>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bundle_fetch.h"
#include "stream_report.h"
#include "texmesh/extension.h"
#include "texmesh/progressive_tile.h"
#include "texmesh/level_choice.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/user_error.h"

#ifdef __EMSCRIPTEN__
#include <emscripten/emscripten.h>
#define TM_EXPORT extern "C" EMSCRIPTEN_KEEPALIVE
#else
#define TM_EXPORT extern "C"
#endif

namespace {

using namespace texmesh;

struct Session {
  CoreDocument core;
  std::vector<TileTables> tables;
  std::vector<std::vector<std::vector<std::uint64_t>>> packOffsets;  // [texture][quality][tile]
  std::size_t level = 0;
  TilePlan plan;
  std::unique_ptr<TileScheduler> scheduler;
  std::optional<TileRequest> pending;  // the request the page is fetching
  double pendingStart = 0;
  std::vector<TileEvent> events;
  std::vector<int> finalQuality;
  std::string out;  // the last JSON handed to the page
  bool stream = false;  // the page asked for the progressive stream's tables
};

std::map<int, std::unique_ptr<Session>> sessions;
int next_handle = 1;
std::string last_error;

Session* find(int handle) {
  last_error.clear();
  const auto it = sessions.find(handle);
  if (it == sessions.end()) {
    last_error = "no such scheduler session: " + std::to_string(handle);
    return nullptr;
  }
  return it->second.get();
}

const char* give(Session& s, const nlohmann::json& j) {
  s.out = j.dump();
  return s.out.c_str();
}

// Runs `body`, turning any exception into last_error and `fallback`.
template <typename F, typename R>
R guarded(F&& body, R fallback) {
  last_error.clear();
  try {
    return body();
  } catch (const std::exception& e) {
    last_error = e.what();
  }
  return fallback;
}

std::string tables_uri(const Session& s) {
  const int b = s.core.ext.tables;
  if (b < 0 || std::size_t(b) >= s.core.bufferUris.size()) throw UserError("the bundle has no tables buffer");
  return s.core.bufferUris[std::size_t(b)];
}

}  // namespace

TM_EXPORT const char* tm_last_error() { return last_error.c_str(); }

// Reads the core file (.gltf text or .glb bytes). Returns a session handle.
TM_EXPORT int tm_open(const std::uint8_t* bytes, std::size_t length, const char* name) {
  return guarded(
      [&] {
        auto s = std::make_unique<Session>();
        s->core = read_core(std::vector<std::uint8_t>(bytes, bytes + length), name);
        const int h = next_handle++;
        sessions[h] = std::move(s);
        return h;
      },
      0);
}

TM_EXPORT void tm_close(int handle) { sessions.erase(handle); }

// The coarsest level whose projected error stays below the threshold, seen from `distance` (<= 0: from
// where a view of that field of view frames the whole core, as the CLI's default).
TM_EXPORT int tm_choose_level(int handle, double distance, double fov_y_degrees, double viewport_height, double pixel_threshold) {
  Session* s = find(handle);
  if (!s) return -1;
  const ViewSetup view{fov_y_degrees, viewport_height, pixel_threshold};
  if (distance <= 0) {
    const auto& lo = s->core.positionMin;
    const auto& hi = s->core.positionMax;
    distance = framing_distance({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, view);
  }
  return int(choose_level(s->core.ext, distance, view));
}

// The next mesh refinement step, by the CLI's rule (next_mesh_step): `held_json` the buffer indices already
// fetched, `samples_json` [[bytes, seconds], ...] of the requests so far (the link model's), `seconds` the
// mesh phase's time left, `compressed` nonzero for a page that decodes EXT_meshopt_compression copies.
// {"level": k or null, "estimate": s, "buffers": [{"index", "uri", "byteLength"}]}.
TM_EXPORT const char* tm_mesh_step(int handle, int current, int wanted, const char* held_json, const char* samples_json, double beta0, double seconds,
                                   int compressed) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&] {
        const std::set<int> held = nlohmann::json::parse(held_json).get<std::set<int>>();
        LinkModel link(beta0, 8);
        for (const auto& sample : nlohmann::json::parse(samples_json)) link.add(sample.at(0).get<std::uint64_t>(), sample.at(1).get<double>());
        const MeshStep step = next_mesh_step(s->core, std::size_t(current), std::size_t(wanted), held,
                                             [&](double bytes, std::size_t requests) { return link.seconds(bytes, requests); }, seconds,
                                             compressed != 0);
        nlohmann::json buffers = nlohmann::json::array();
        for (int b : step.buffers)
          buffers.push_back({{"index", b}, {"uri", s->core.bufferUris[std::size_t(b)]}, {"byteLength", s->core.bufferLengths[std::size_t(b)]}});
        return give(*s, {{"level", step.level ? nlohmann::json(*step.level) : nlohmann::json(nullptr)}, {"estimate", step.estimate}, {"buffers", buffers}});
      },
      "null");
}

// What the page must fetch of the tables buffer for `level`: {"uri", "byteLength", "ranges": [[offset, length], ...]};
// with `progressive` (when every texture has the stream) also the progressive tiles' tables, which
// tm_set_tables then reads.
TM_EXPORT const char* tm_table_ranges(int handle, int level, int rate_distortion, int progressive) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&] {
        s->stream = progressive != 0 && !s->core.ext.textures.empty();
        for (const TiledTexture& t : s->core.ext.textures) s->stream = s->stream && t.progressive && t.rateDistortion;
        nlohmann::json ranges = nlohmann::json::array();
        for (const ByteRange& r : table_ranges(s->core, std::size_t(level), rate_distortion != 0 || s->stream, s->stream)) ranges.push_back({r.offset, r.length});
        const std::string uri = tables_uri(*s);
        return give(*s, {{"uri", uri}, {"byteLength", s->core.bufferLengths[std::size_t(s->core.ext.tables)]}, {"ranges", ranges}});
      },
      "null");
}

// The tables buffer, its whole declared length, the ranges above filled in (the rest may be zeros).
TM_EXPORT int tm_set_tables(int handle, const std::uint8_t* bytes, std::size_t length) {
  Session* s = find(handle);
  if (!s) return 0;
  return guarded(
      [&] {
        const std::map<std::string, std::vector<std::uint8_t>> fetched{{tables_uri(*s), std::vector<std::uint8_t>(bytes, bytes + length)}};
        const tinygltf::Model model = parse_core(s->core, fetched);
        s->tables.clear();
        s->packOffsets.clear();
        for (std::size_t t = 0; t < s->core.ext.textures.size(); ++t) {
          // Tables a server garbled are refused here (the page keeps the fallback texture).
          s->tables.push_back(read_tile_tables(model, s->core.ext.textures[t], t));
          if (s->stream) s->tables.back().progressive = read_progressive_tables(model, s->core.ext.textures[t], t, s->tables.back().used);
          s->packOffsets.push_back(pack_offsets(s->core.ext.textures[t], s->tables.back()));
        }
        return 1;
      },
      0);
}

// Plans the texture phase of `level` (T0 seconds, beta0 bytes per second) under `policy`. Returns the
// number of tiles planned, or -1.
TM_EXPORT int tm_start(int handle, int level, const char* policy, double T0, double beta0) {
  Session* s = find(handle);
  if (!s) return -1;
  return guarded(
      [&] {
        const auto p = parse_policy(policy);
        if (!p) throw UserError(std::string("unknown policy: ") + policy);
        if (s->tables.size() != s->core.ext.textures.size()) throw UserError("the tables have not been set");
        s->level = std::size_t(level);
        s->plan = plan_tiles(s->core.ext, s->tables, s->level, T0, beta0);
        s->scheduler = make_scheduler(*p, s->plan);
        s->events.clear();
        s->finalQuality.assign(s->plan.items.size(), -1);
        s->pending.reset();
        return int(s->plan.items.size());
      },
      -1);
}

// The next tile to fetch, `elapsed` seconds into the texture phase, with where it lives:
// {"item", "texture", "tile", "x", "y", "x0", "y0", "width", "height", "quality", "bytes", "tileUri",
//  "packUri", "offset", "tablesUri", "estimate", "cancelAt", "upgrade"}; "null" when the texture is done.
TM_EXPORT const char* tm_next(int handle, double elapsed) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&]() -> const char* {
        if (!s->scheduler) throw UserError("tm_next before tm_start");
        s->pending = s->scheduler->next(elapsed);
        if (!s->pending) return "null";
        const TileRequest& r = *s->pending;
        s->pendingStart = elapsed;
        const TileItem& item = s->plan.items[r.item];
        const TiledTexture& tex = s->core.ext.textures[std::size_t(item.texture)];
        const TileRect rect = tile_rect(tex, item.tile);
        const int q = item.qualities[r.quality];
        nlohmann::json j{{"item", r.item}, {"texture", item.texture}, {"tile", item.tile}, {"x", rect.column}, {"y", rect.row},
                         {"x0", rect.x0}, {"y0", rect.y0}, {"width", rect.width}, {"height", rect.height}, {"quality", q},
                         {"bytes", r.bytes}, {"estimate", r.estimate}, {"upgrade", r.upgrade},
                         {"tablesUri", expand_uri_template(tex.jpegTablesUri, q)}};
        j["cancelAt"] = std::isfinite(r.cancelAt) ? nlohmann::json(r.cancelAt) : nlohmann::json(nullptr);
        j["tileUri"] = tex.tileUri.empty() ? nlohmann::json(nullptr) : nlohmann::json(expand_uri_template(tex.tileUri, q, rect.column, rect.row));
        if (!tex.packUri.empty()) {
          j["packUri"] = expand_uri_template(tex.packUri, q);
          j["offset"] = s->packOffsets[std::size_t(item.texture)][r.quality][item.tile];
        }
        return give(*s, j);
      },
      "null");
}

namespace {
int finish_pending(Session& s, double actual, const char* fault) {
  if (!s.pending) throw UserError("no tile is pending");
  TileEvent e = start_event(s.plan, *s.pending, s.events.size(), s.pendingStart);
  e.act = actual;
  e.deltaT = e.est - e.act;
  if (fault) {
    e.fault = fault;
    e.cancelled = std::strcmp(fault, "cancelled at the deadline") == 0;
    s.scheduler->failed(*s.pending, actual);
  } else {
    s.finalQuality[s.pending->item] = std::max(s.finalQuality[s.pending->item], e.quality);
    s.scheduler->completed(*s.pending, actual);
  }
  s.events.push_back(std::move(e));
  s.pending.reset();
  return 1;
}
}  // namespace

// The pending tile arrived after `actual` seconds. Returns 0 when no tile was pending.
TM_EXPORT int tm_completed(int handle, double actual) {
  Session* s = find(handle);
  return s ? guarded([&] { return finish_pending(*s, actual, nullptr); }, 0) : 0;
}

// The pending tile failed (or was cancelled) after `spent` seconds, for `reason`.
TM_EXPORT int tm_failed(int handle, double spent, const char* reason) {
  Session* s = find(handle);
  return s ? guarded([&] { return finish_pending(*s, spent, reason && *reason ? reason : "failed"); }, 0) : 0;
}

// The texture phase's report, the fields `texmesh-gltf stream` writes under "texture".
TM_EXPORT const char* tm_report(int handle, double T0) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&] {
        if (!s->scheduler) throw UserError("tm_report before tm_start");
        const TransferOutcome o = summarize_transfer(s->plan, s->events, s->finalQuality, T0);
        return give(*s, texture_outcome_json(o, s->plan, s->core.ext));
      },
      "null");
}

// The progressive stream of every texture, for the page's reader (after tm_set_tables of a session whose
// tm_table_ranges asked for it), "null" when there is none: per texture {"uri", "byteLength",
// "headerLength", "strips": [{"frame": [offset, length], "scanMarkers": [[offset, length], ...]}],
// "tileStrips", "scanSizes" (per tile, per scan), "rects" (per tile: [x0, y0, width, height]), "steps":
// [[tile, scans after, offset in the file, bytes, gain per byte], ...]}.
TM_EXPORT const char* tm_stream_plan(int handle) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&]() -> const char* {
        if (!s->stream || s->tables.size() != s->core.ext.textures.size()) return "null";
        nlohmann::json textures = nlohmann::json::array();
        for (std::size_t t = 0; t < s->tables.size(); ++t) {
          const TiledTexture& tex = s->core.ext.textures[t];
          const ProgressiveTiles& p = *tex.progressive;
          const ProgressiveTables& pt = *s->tables[t].progressive;
          nlohmann::json strips = nlohmann::json::array();
          for (const StreamStrip& strip : p.strips) {
            nlohmann::json markers = nlohmann::json::array();
            for (const ByteRange& m : strip.scanMarkers) markers.push_back({m.offset, m.length});
            strips.push_back({{"frame", {strip.frame.offset, strip.frame.length}}, {"scanMarkers", markers}});
          }
          nlohmann::json rects = nlohmann::json::array(), sizes = nlohmann::json::array();
          for (std::uint32_t tile = 0; tile < tex.tileCount(); ++tile) {
            const TileRect r = tile_rect(tex, tile);
            rects.push_back({r.x0, r.y0, r.width, r.height});
            sizes.push_back(std::vector<std::uint32_t>(pt.scanSizes.begin() + std::ptrdiff_t(tile * p.scans), pt.scanSizes.begin() + std::ptrdiff_t((tile + 1) * p.scans)));
          }
          const std::vector<StreamStepPlace> places = progressive_step_places(p, pt, s->tables[t].rd->fallbackDistortions);
          nlohmann::json steps = nlohmann::json::array();
          for (std::size_t i = 0; i < places.size(); ++i) steps.push_back({pt.steps[2 * i], pt.steps[2 * i + 1], places[i].offset, places[i].bytes, places[i].gain});
          textures.push_back({{"uri", p.uri}, {"byteLength", p.byteLength}, {"headerLength", p.headerLength}, {"strips", strips}, {"tileStrips", pt.tileStrips},
                              {"scanSizes", sizes}, {"rects", rects}, {"steps", steps}});
        }
        return give(*s, textures);
      },
      "null");
}

// The report of the page's read of the progressive stream (the fields `texmesh-gltf stream` writes under
// "texture"), from its events: [{"texture", "tile", "scans" (0 for a failed or cut request), "bytes",
// "start", "est", "act", "fault"?, "cancelled"?}, ...] in their order.
TM_EXPORT const char* tm_stream_report(int handle, int level, double T0, double beta0, const char* events_json) {
  Session* s = find(handle);
  if (!s) return "null";
  return guarded(
      [&] {
        if (!s->stream) throw UserError("tm_stream_report without the stream's tables");
        const TilePlan plan = plan_tiles(s->core.ext, s->tables, std::size_t(level), T0, beta0);
        std::vector<TileEvent> events;
        for (const auto& j : nlohmann::json::parse(events_json)) {
          TileEvent e;
          e.order = events.size();
          e.texture = j.at("texture").get<int>();
          e.tile = j.at("tile").get<std::uint32_t>();
          e.scans = j.value("scans", 0u);
          e.bytes = j.at("bytes").get<std::uint64_t>();
          e.start = j.at("start").get<double>();
          e.est = j.at("est").get<double>();
          e.act = j.at("act").get<double>();
          e.deltaT = e.est - e.act;
          e.fault = j.value("fault", std::string());
          e.cancelled = j.value("cancelled", false);
          if (e.texture < 0 || std::size_t(e.texture) >= s->core.ext.textures.size() || e.tile >= s->core.ext.textures[std::size_t(e.texture)].tileCount())
            throw UserError("an event names a tile the bundle does not have");
          events.push_back(std::move(e));
        }
        const TransferOutcome o = summarize_stream(plan, s->tables, std::move(events), T0);
        return give(*s, texture_outcome_json(o, plan, s->core.ext));
      },
      "null");
}
