#include "texmesh/recorded_tiles.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <utility>

#include "texmesh/user_error.h"

namespace texmesh {

namespace {

constexpr std::uintmax_t kLargestReport = 64u << 20;  // far above any bundle's report; a bound for hostile files

std::string read_small_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot read the report");
  std::string text;
  char chunk[65536];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, std::size_t(in.gcount()));
    if (text.size() > kLargestReport) throw UserError(path + ": larger than any report (64 MB)");
  }
  return text;
}

class RecordedScheduler : public TileScheduler {
 public:
  RecordedScheduler(const TilePlan& plan, const std::vector<RecordedTile>& tiles, std::vector<std::string>& problems) {
    std::map<std::pair<int, std::uint32_t>, std::size_t> item_of;
    for (std::size_t i = 0; i < plan.items.size(); ++i) item_of[{plan.items[i].texture, plan.items[i].tile}] = i;
    std::vector<bool> seen(plan.items.size(), false);
    for (const RecordedTile& t : tiles) {
      const auto it = item_of.find({t.texture, t.tile});
      const std::string name = "tile " + std::to_string(t.tile) + " of texture " + std::to_string(t.texture);
      if (it == item_of.end()) {
        problems.push_back("recorded " + name + " skipped: not among this level's tiles");
        continue;
      }
      const TileItem& item = plan.items[it->second];
      const auto q = std::find(item.qualities.begin(), item.qualities.end(), t.quality);
      if (q == item.qualities.end()) {
        problems.push_back("recorded " + name + " skipped: quality " + std::to_string(t.quality) + " is not on the bundle's ladder");
        continue;
      }
      TileRequest r;
      r.item = it->second;
      r.quality = std::size_t(q - item.qualities.begin());
      r.bytes = plan.size(r.item, r.quality);
      r.upgrade = seen[r.item];
      seen[r.item] = true;
      requests_.push_back(r);
    }
  }

  std::optional<TileRequest> next(double) override {
    if (next_ >= requests_.size()) return std::nullopt;
    return requests_[next_];
  }
  void completed(const TileRequest&, double) override { advance(); }
  void failed(const TileRequest& r, double) override {
    if (++attempts_ >= kMaxTileAttempts) {
      given_up_.push_back(r.item);
      advance();
    }
  }
  std::vector<std::size_t> dropped() const override { return given_up_; }

 private:
  void advance() {
    ++next_;
    attempts_ = 0;
  }
  std::vector<TileRequest> requests_;
  std::size_t next_ = 0;
  int attempts_ = 0;
  std::vector<std::size_t> given_up_;
};

}  // namespace

RecordedTiles read_recorded_tiles(const std::string& path) {
  const nlohmann::json report = nlohmann::json::parse(read_small_file(path), nullptr, false);
  if (report.is_discarded() || !report.is_object()) throw UserError(path + ": not a JSON report");
  RecordedTiles out;
  try {
    if (report.contains("level") && report["level"].contains("reached")) out.level = report["level"]["reached"].get<std::size_t>();
    if (!report.contains("texture") || !report["texture"].is_object() || !report["texture"].contains("tiles"))
      throw UserError(path + ": no texture.tiles list (a report of `stream` or of the browser runtime has one)");
    for (const auto& e : report["texture"]["tiles"]) {
      if (e.contains("fault") || e.value("cancelled", false)) continue;
      if (e.contains("scans")) {  // a step of the progressive stream: the steps that came are its first ones
        out.streamSteps = out.streamSteps.value_or(0) + 1;
        continue;
      }
      out.tiles.push_back({e.at("texture").get<int>(), e.at("tile").get<std::uint32_t>(), e.at("quality").get<int>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw UserError(path + ": malformed report: " + e.what());
  }
  if (out.streamSteps && !out.tiles.empty()) throw UserError(path + ": lists both steps of the progressive stream and tiles of the ladder");
  return out;
}

std::unique_ptr<TileScheduler> make_recorded_scheduler(const TilePlan& plan, const std::vector<RecordedTile>& tiles, std::vector<std::string>& problems) {
  return std::make_unique<RecordedScheduler>(plan, tiles, problems);
}

}  // namespace texmesh
