#include "texmesh/stream_session.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "bundle_fetch.h"
#include "core_prefix.h"
#include "output_texture.h"
#include "stream_report.h"
#include "texmesh/accessor_data.h"
#include "texmesh/level_export.h"
#include "texmesh/texture_transfer.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"
#include "texture_canvas.h"

namespace texmesh {
namespace {

// A failed request is tried again after this long, doubled each time (and never past the deadline).
constexpr double kFirstBackoff = 0.1;
// The texture phase is not started with less time than this: one round trip and a tile.
constexpr double kShortestTexturePhase = 0.05;

bool is_timeout(const std::string& error) { return error.rfind("timed out", 0) == 0; }

// The materials stop using every texture that shows `image` (in any of glTF's five texture slots).
void unmap_image(tinygltf::Model& model, int image) {
  auto shows = [&](int texture) { return texture >= 0 && std::size_t(texture) < model.textures.size() && model.textures[std::size_t(texture)].source == image; };
  for (tinygltf::Material& m : model.materials) {
    for (int* slot : {&m.pbrMetallicRoughness.baseColorTexture.index, &m.pbrMetallicRoughness.metallicRoughnessTexture.index, &m.normalTexture.index,
                      &m.occlusionTexture.index, &m.emissiveTexture.index})
      if (shows(*slot)) *slot = -1;
  }
}

// Every request of the mesh phase, how long it took, and the link they measured together.
struct MeshRequests {
  nlohmann::json log = nlohmann::json::array();
  std::uint64_t bytes = 0;
  double seconds = 0;  // time the requests took, waits between attempts excluded
  std::vector<std::pair<std::uint64_t, double>> samples;  // (bytes, seconds) of each successful request
};

// One file (or range) with retries that back off. Timeouts are not retried: the deadline has come.
FetchResult fetch_with_retries(Transport& transport, const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected,
                               MeshRequests& log, const std::function<bool()>& cancelled, bool give_up_early = true) {
  FetchResult r;
  double backoff = kFirstBackoff;
  for (int attempt = 0; attempt < kMaxTileAttempts; ++attempt) {
    if (attempt > 0) {
      if (transport.now() + backoff >= deadline) break;
      transport.wait(backoff);
      backoff *= 2;
    }
    if (cancelled && cancelled()) {
      r = {};
      r.error = "interrupted";
      return r;
    }
    r = transport.fetch(uri, range, deadline, expected, give_up_early);
    nlohmann::json req{{"uri", uri}, {"seconds", r.seconds}};
    if (range) req["range"] = {range->offset, range->length};
    log.seconds += r.seconds;
    if (r.ok) {
      req["bytes"] = r.bytes.size();
      log.log.push_back(req);
      log.bytes += r.bytes.size();
      log.samples.emplace_back(r.bytes.size(), r.seconds);
      return r;
    }
    req["fault"] = r.error;
    log.log.push_back(req);
    if (is_timeout(r.error) || r.error == "interrupted" || !r.rangeHonoured) return r;
  }
  return r;
}

std::array<double, 3> vec3(const std::vector<double>& v) {
  if (v.size() != 3) throw UserError("the core mesh's POSITION accessor has no 3-component min/max");
  return {v[0], v[1], v[2]};
}

int image_of_texture(const tinygltf::Model& m, int texture) {
  if (texture < 0 || std::size_t(texture) >= m.textures.size()) return -1;
  return m.textures[std::size_t(texture)].source;
}

// The session's state between its phases.
class Session {
 public:
  Session(Transport& transport, const std::string& core_uri, const StreamOptions& o, Progress& progress)
      : t_(transport), core_uri_(core_uri), o_(o), progress_(progress) {}

  StreamResult run();

 private:
  bool cancelled() const {
    if (o_.cancelled && o_.cancelled()) interrupted_ = true;
    return interrupted_;
  }
  // Records a problem; a fault of the source (not the deadline, not the user) marks the result.
  void problem(const std::string& what, const std::string& error) {
    result_.problems.push_back(what + ": " + error);
    if (error == "interrupted") interrupted_ = true;
    else if (!is_timeout(error)) source_failed_ = true;
  }
  void fetch_core_files();
  void refine_mesh();
  bool fetch_tables();
  // The progressive policy, and every texture has the stream (else that policy runs the ladder).
  bool progressive_wanted() const {
    if ((o_.policy != SchedulePolicy::Progressive && !o_.recordedSteps) || o_.recordedTiles || core_.ext.textures.empty()) return false;
    for (const TiledTexture& t : core_.ext.textures)
      if (!t.progressive || !t.rateDistortion) return false;
    return true;
  }
  void stream_texture();
  void assemble();
  // Fetches every buffer in `buffers` not yet held, whole; false (and a problem) when one fails.
  bool fetch_buffers(const std::vector<int>& buffers, double deadline, const std::string& purpose);
  double link_seconds(double bytes, std::size_t requests) const;
  void step_progress(std::string_view step) {
    try {
      progress_.begin(step, 0);
    } catch (const Cancelled&) {
      interrupted_ = true;
    }
  }

  Transport& t_;
  const std::string& core_uri_;
  const StreamOptions& o_;
  Progress& progress_;
  StreamResult result_;
  CoreDocument core_;
  tinygltf::Model model_;
  std::set<int> held_;  // external buffers fetched whole
  MeshRequests mesh_;
  std::vector<TileTables> tables_;
  std::vector<ImageBytes> images_;
  std::vector<TextureCanvas> canvases_;
  std::optional<TextureTransfer> texture_;
  nlohmann::json steps_ = nlohmann::json::array();
  nlohmann::json tables_report_ = nlohmann::json::object();
  double deadline_ = 0;
  double beta0_ = 0;
  double texture_start_ = 0;
  mutable bool interrupted_ = false;
  bool source_failed_ = false;
};

double Session::link_seconds(double bytes, std::size_t requests) const {
  LinkModel link(beta0_, 8);
  for (const auto& [b, s] : mesh_.samples) link.add(b, s);
  return link.seconds(bytes, requests);
}

bool Session::fetch_buffers(const std::vector<int>& buffers, double deadline, const std::string& purpose) {
  for (int b : buffers) {
    if (held_.contains(b)) continue;
    const std::string& uri = core_.bufferUris[std::size_t(b)];
    FetchResult r = fetch_with_retries(t_, uri, std::nullopt, deadline, core_.bufferLengths[std::size_t(b)], mesh_, o_.cancelled);
    if (!r.ok) {
      problem(purpose + ": " + t_.location(uri), r.error);
      return false;
    }
    model_.buffers[std::size_t(b)].data = std::move(r.bytes);
    held_.insert(b);
  }
  return true;
}

// The floor: everything a model of the fallback level needs. Failing here is failing altogether.
void Session::fetch_core_files() {
  const double user_deadline = o_.clockOrigin + o_.timeLimit;
  double floor_deadline = user_deadline;  // until the output's planned time is known
  // The floor waits for its deadline rather than give up early: the link may still recover.
  auto required = [&](const std::string& uri, std::uint64_t expected) {
    FetchResult r = fetch_with_retries(t_, uri, std::nullopt, floor_deadline, expected, mesh_, o_.cancelled, false);
    if (r.error == "interrupted" || cancelled()) throw Cancelled();
    if (!r.ok) throw UserError(t_.location(uri) + ": cannot fetch (" + r.error + ")");
    return std::move(r.bytes);
  };
  core_ = read_core(required(core_uri_, 0), core_uri_);
  const StreamingExtension& ext = core_.ext;
  if (ext.levels.empty()) throw UserError(core_uri_ + ": the extension lists no levels");
  if (std::size_t(ext.fallbackLevel) >= ext.levels.size()) throw UserError(core_uri_ + ": fallbackLevel is not a level");
  std::uint64_t texels = 0;
  for (const TiledTexture& tex : ext.textures) texels += std::uint64_t(tex.width) * tex.height;
  floor_deadline = deadline_ = user_deadline - (o_.outputSeconds ? o_.outputSeconds(texels) : 0.0);

  // The core buffer first; the fallback level's blocks come out of it when it is uncompressed, so only
  // the level's indices (and, for a Draco core, its blocks) remain to fetch.
  std::map<std::string, std::vector<std::uint8_t>> core_buffer;
  if (!core_.bufferUris.empty() && !core_.bufferUris[0].empty()) {
    core_buffer[core_.bufferUris[0]] = required(core_.bufferUris[0], core_.bufferLengths[0]);
    held_.insert(0);
  }
  model_ = parse_core(core_, core_buffer);
  held_.merge(fill_fallback_blocks_from_core(model_, ext));
  for (int b : level_buffers(core_, std::size_t(ext.fallbackLevel))) {
    if (held_.contains(b)) continue;
    model_.buffers[std::size_t(b)].data = required(core_.bufferUris[std::size_t(b)], core_.bufferLengths[std::size_t(b)]);
    held_.insert(b);
  }
  // The images come after the mesh: a link too slow for them by the deadline still gets the mesh, a tiled
  // texture's fallback shown in a neutral grey (what a canvas without a fallback starts as), a material
  // map left out (grey would be a wrong map, not a neutral one).
  std::set<int> fallback_images;
  for (const TiledTexture& tex : ext.textures) fallback_images.insert(image_of_texture(model_, tex.texture));
  for (std::size_t i = 0; i < model_.images.size(); ++i) {
    const tinygltf::Image& img = model_.images[i];
    ImageBytes ib;
    if (img.bufferView >= 0) {
      const auto view = buffer_view_bytes(model_, img.bufferView);
      ib.bytes.assign(view.begin(), view.end());
    } else {
      FetchResult r = fetch_with_retries(t_, img.uri, std::nullopt, deadline_, 0, mesh_, o_.cancelled);
      if (r.error == "interrupted" || cancelled()) throw Cancelled();
      if (r.ok) {
        ib.bytes = std::move(r.bytes);
      } else if (fallback_images.contains(int(i))) {
        problem("fallback image " + t_.location(img.uri) + " (grey instead)", r.error);
      } else {
        problem("material map " + t_.location(img.uri) + " (left out)", r.error);
        unmap_image(model_, int(i));
      }
    }
    ib.mimeType = image_mime_type(ib.bytes);
    if (ib.mimeType.empty() && !ib.bytes.empty()) throw UserError(core_uri_ + ": image '" + img.name + img.uri + "' is neither JPEG nor PNG");
    if (ib.bytes.empty()) ib = {TextureCanvas(16, 16, {}).encode_jpeg(90), "image/jpeg"};
    images_.push_back(std::move(ib));
  }
  result_.level = std::size_t(ext.fallbackLevel);
  beta0_ = o_.bandwidth > 0 ? o_.bandwidth : double(mesh_.bytes) / std::max(mesh_.seconds, 1e-6);
}

// Level by level toward the level the view asks for, each step the finest that the link can carry within
// the mesh's share of the time left; a failed step leaves the last complete level.
void Session::refine_mesh() {
  const StreamingExtension& ext = core_.ext;
  const double distance = o_.distance ? *o_.distance : framing_distance(vec3(core_.positionMin), vec3(core_.positionMax), o_.view);
  if (o_.level && *o_.level >= ext.levels.size())
    throw UserError("level " + std::to_string(*o_.level) + " does not exist: the bundle has " + std::to_string(ext.levels.size()) + " levels");
  const std::size_t wanted = std::max(o_.level ? *o_.level : choose_level(ext, distance, o_.view), result_.level);
  result_.wantedLevel = wanted;
  const double mesh_end = t_.now() + o_.meshShare * std::max(0.0, deadline_ - t_.now());
  step_progress("mesh");
  while (result_.level < wanted && !cancelled()) {
    const MeshStep next = next_mesh_step(core_, result_.level, wanted, held_, [this](double bytes, std::size_t requests) { return link_seconds(bytes, requests); },
                                         mesh_end - t_.now());
    const std::optional<std::size_t> step = next.level;
    const double estimate = next.estimate;
    if (!step) {
      result_.problems.push_back("level " + std::to_string(result_.level + 1) + " and finer not fetched: the link would need " +
                                 std::to_string(estimate) + " s, the mesh's share of the time left is " + std::to_string(std::max(0.0, mesh_end - t_.now())) + " s");
      break;
    }
    const double begin = t_.now();
    // A step may run a little past the mesh's share (the estimate is an estimate), never past a quarter of
    // what the texture was left.
    const double step_deadline = std::min(deadline_, mesh_end + 0.25 * (deadline_ - mesh_end));
    const bool ok = fetch_buffers(next.buffers, step_deadline, "level " + std::to_string(*step));
    steps_.push_back({{"level", *step}, {"estimate", estimate}, {"seconds", t_.now() - begin}, {"complete", ok}});
    if (!ok) break;
    result_.level = *step;
  }
  result_.report["level"] = {{"wanted", wanted},
                             {"reached", result_.level},
                             {"forced", o_.level.has_value()},
                             {"distance", distance},
                             {"projectedErrorPixels", projected_error_pixels(ext.levels[result_.level].error.max, distance, o_.view)},
                             {"vertexCount", ext.levels[result_.level].vertexCount},
                             {"triangleCount", ext.levels[result_.level].triangleCount},
                             {"steps", steps_}};
}

// The reached level's rows of the tile tables, into the model's tables buffer.
bool Session::fetch_tables() {
  const StreamingExtension& ext = core_.ext;
  const int b = ext.tables;
  if (b < 0 || std::size_t(b) >= core_.bufferUris.size()) {
    result_.problems.push_back("the bundle has no tables buffer: no tiles");
    return false;
  }
  const std::string& uri = core_.bufferUris[std::size_t(b)];
  if (!uri.empty() && !held_.contains(b)) {
    auto& data = model_.buffers[std::size_t(b)].data;
    std::uint64_t got = 0;
    bool whole = false;
    for (const ByteRange& range : table_ranges(core_, result_.level, o_.policy == SchedulePolicy::RateDistortion || o_.policy == SchedulePolicy::Progressive, progressive_wanted())) {
      FetchResult r = fetch_with_retries(t_, uri, range, deadline_, 0, mesh_, o_.cancelled);
      if (!r.ok && !r.rangeHonoured) {
        whole = true;  // a host without Range support: the whole buffer it is
        break;
      }
      if (!r.ok) {
        problem("tile tables: " + t_.location(uri), r.error);
        return false;
      }
      if (range.offset + r.bytes.size() > data.size()) throw UserError(core_uri_ + ": a tile table lies outside the tables buffer");
      std::copy(r.bytes.begin(), r.bytes.end(), data.begin() + std::ptrdiff_t(range.offset));
      got += r.bytes.size();
    }
    if (whole) {
      FetchResult r = fetch_with_retries(t_, uri, std::nullopt, deadline_, core_.bufferLengths[std::size_t(b)], mesh_, o_.cancelled);
      if (!r.ok) {
        problem("tile tables: " + t_.location(uri), r.error);
        return false;
      }
      got = r.bytes.size();
      data = std::move(r.bytes);
      held_.insert(b);
    }
    tables_report_ = {{"bytes", got}, {"of", core_.bufferLengths[std::size_t(b)]}, {"byRange", !whole}};
  }
  // Tables a server garbled leave the texture at the fallback; past the core nothing throws.
  try {
    for (std::size_t t = 0; t < ext.textures.size(); ++t) {
      tables_.push_back(read_tile_tables(model_, ext.textures[t], t));
      if (progressive_wanted()) tables_.back().progressive = read_progressive_tables(model_, ext.textures[t], t, tables_.back().used);
    }
  } catch (const UserError& e) {
    tables_.clear();
    problem("tile tables", e.what());
    return false;
  }
  return true;
}

void Session::stream_texture() {
  const StreamingExtension& ext = core_.ext;
  // The canvases start as the fallback images, so a tile that never arrives shows the coarse texture.
  for (const TiledTexture& tex : ext.textures) {
    const int image = image_of_texture(model_, tex.texture);
    canvases_.emplace_back(int(tex.width), int(tex.height), image >= 0 ? std::span<const std::uint8_t>(images_[std::size_t(image)].bytes) : std::span<const std::uint8_t>());
  }
  texture_start_ = t_.now();
  result_.meshSeconds = texture_start_ - o_.clockOrigin;
  const double T0 = deadline_ - texture_start_;
  if (T0 < kShortestTexturePhase) {
    result_.problems.push_back("no texture tiles: the mesh phase left " + std::to_string(std::max(0.0, T0)) + " s");
    return;
  }
  TextureTransferOptions to;
  to.policy = o_.policy;
  to.T0 = T0;
  to.beta0 = beta0_;
  to.hardDeadline = deadline_;
  to.cancelled = [this] { return cancelled(); };
  if (o_.recordedTiles) to.recorded = &*o_.recordedTiles;
  if (o_.recordedSteps) {
    if (!progressive_wanted()) {
      result_.problems.push_back("no texture tiles: the recording is of a progressive stream, which the bundle does not have");
      return;
    }
    to.policy = SchedulePolicy::Progressive;
    to.stepLimit = o_.recordedSteps;
  }
  texture_ = transfer_texture(t_, ext, tables_, result_.level, to, &canvases_, progress_);
  result_.problems.insert(result_.problems.end(), texture_->problems.begin(), texture_->problems.end());
  if (texture_->interrupted) interrupted_ = true;
  // A fault costs the result only when its tile never arrived (a retry that succeeded lost nothing).
  std::set<std::pair<int, std::uint32_t>> arrived, faulty;
  for (const TileEvent& e : texture_->outcome.events) {
    if (e.fault.empty()) arrived.insert({e.texture, e.tile});
    else if (!e.cancelled && e.fault != "interrupted") faulty.insert({e.texture, e.tile});
  }
  for (const auto& tile : faulty)
    if (!arrived.contains(tile)) source_failed_ = true;
  if (texture_->corruptTiles > 0) source_failed_ = true;  // bytes of the stream that do not decode: the source's fault
  if (texture_->outcome.dropped > 0)
    result_.problems.push_back(std::to_string(texture_->outcome.dropped) + " of " + std::to_string(texture_->plan.items.size()) +
                               " tiles keep the fallback texture (" + (o_.recordedTiles || o_.recordedSteps ? "not in the recording" : "the time ran out") + ", or they failed 3 times)");
}

void Session::assemble() {
  const StreamingExtension& ext = core_.ext;
  nlohmann::json& report = result_.report;
  const double transfer_end = t_.now();
  if (texture_) {
    report["texture"] = texture_outcome_json(texture_->outcome, texture_->plan, ext);
    report["texture"]["wireBytes"] = texture_->wireBytes;
    if (texture_->outcome.stepCount > 0)
      report["texture"]["stream"] = texture_->packsRefused ? "range refused: one plain request" : "range requests";
    else
      report["texture"]["packs"] = ext.textures.front().packUri.empty() ? "absent" : texture_->packsRefused ? "range refused: tile files used" : "range requests";
    nlohmann::json written = nlohmann::json::array();
    for (std::size_t t = 0; t < ext.textures.size(); ++t) {
      const int image = image_of_texture(model_, ext.textures[t].texture);
      const OutputTexture out = output_texture(canvases_[t], texture_->outcome, int(t), ext.textures[t].qualities.back());
      if (image >= 0 && out.tiles > 0) images_[std::size_t(image)] = {out.jpeg, "image/jpeg"};
      written.push_back({{"texture", t}, {"tilesDelivered", out.tiles}, {"jpegQuality", out.quality}, {"bytes", out.tiles ? out.jpeg.size() : 0}});
    }
    report["texture"]["output"] = written;
    result_.texture = texture_->outcome;
  } else {
    report["texture"] = {{"T0", std::max(0.0, deadline_ - texture_start_)}, {"skipped", ext.textures.empty() ? "the bundle has no tiled texture" : "no time or no tables for tiles"}};
    result_.texture.T0 = std::max(0.0, deadline_ - texture_start_);
  }
  result_.status = interrupted_ ? StreamStatus::Interrupted : source_failed_ ? StreamStatus::SourceFailed : StreamStatus::Complete;
  report["status"] = status_name(result_.status);
  report["problems"] = result_.problems;
  report["mesh"] = {{"seconds", result_.meshSeconds}, {"bytes", mesh_.bytes}, {"requests", mesh_.log}};
  if (!tables_report_.empty()) report["tables"] = tables_report_;
  std::uint64_t texture_wire = texture_ ? texture_->wireBytes : 0;
  const double total = transfer_end - o_.clockOrigin;
  report["total"] = {{"seconds", total},
                     {"deadline", deadline_ - o_.clockOrigin},
                     {"bytes", mesh_.bytes + texture_wire},
                     {"surplusSeconds", o_.timeLimit - total},
                     {"surplusPercent", (o_.timeLimit - total) / o_.timeLimit * 100},
                     {"plannedOutputSeconds", o_.timeLimit - (deadline_ - o_.clockOrigin)},
                     {"assemblySeconds", 0.0}};
  result_.received = standalone_level(model_, images_, result_.level);
  report["total"]["assemblySeconds"] = t_.now() - transfer_end;
}

StreamResult Session::run() {
  if (!(o_.timeLimit > 0) || !std::isfinite(o_.timeLimit)) throw UserError("the time limit must be a positive number of seconds");
  if (o_.bandwidth < 0 || !std::isfinite(o_.bandwidth)) throw UserError("the bandwidth must be positive");
  if (o_.distance && !(*o_.distance > 0)) throw UserError("the viewing distance must be positive");
  if (!(o_.meshShare >= 0 && o_.meshShare <= 1)) throw UserError("the mesh's share of the time must be between 0 and 1");
  step_progress("core");
  if (interrupted_) throw Cancelled();
  fetch_core_files();
  nlohmann::json& report = result_.report;
  report["units"] = {{"time", "seconds"}, {"bytes", "bytes"}, {"bandwidth", "bytes per second (1 KB = 1000 bytes)"}};
  report["source"] = t_.location(core_uri_);
  // The policy that runs: progressive needs the bundle's stream, and runs rd without it.
  report["policy"] = o_.recordedTiles || o_.recordedSteps ? "recorded" : policy_name(o_.policy == SchedulePolicy::Progressive && !progressive_wanted() ? SchedulePolicy::RateDistortion : o_.policy);
  if (o_.policy == SchedulePolicy::Progressive && !progressive_wanted() && !o_.recordedTiles && !o_.recordedSteps) report["policyAsked"] = policy_name(o_.policy);
  report["timeLimit"] = o_.timeLimit;
  report["beta0Source"] = o_.bandwidth > 0 ? "given" : "measured on the mesh phase's requests";
  refine_mesh();
  try {
    progress_.end();
  } catch (const Cancelled&) {  // past the core, a stop keeps what arrived
    interrupted_ = true;
  }
  const bool has_tables = !core_.ext.textures.empty() && !cancelled() && fetch_tables();
  texture_start_ = t_.now();  // stream_texture moves it past the canvases' set-up
  result_.meshSeconds = texture_start_ - o_.clockOrigin;
  report["beta0"] = beta0_;
  if (has_tables && !cancelled()) stream_texture();
  assemble();
  return std::move(result_);
}

}  // namespace

const char* status_name(StreamStatus s) {
  switch (s) {
    case StreamStatus::Complete: return "complete";
    case StreamStatus::SourceFailed: return "source failed";
    case StreamStatus::Interrupted: return "interrupted";
  }
  return "?";
}

StreamResult stream_bundle(Transport& transport, const std::string& core_uri, const StreamOptions& o, Progress& progress) {
  Session session(transport, core_uri, o, progress);
  return session.run();
}

}  // namespace texmesh
