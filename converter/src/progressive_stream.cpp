// The texture's embedded stream of progressive scans (progressive_stream.h).
#include "progressive_stream.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <stdexcept>

#include "parallel.h"
#include "texmesh/jpeg_codec.h"
#include "weighted_error.h"

namespace texmesh {
namespace {

// Used tiles by size; tiles of one size that are whole MCUs share strips of at most 65535 rows, any
// other tile (an edge of a texture that is not whole tiles) is a strip of its own.
std::vector<std::vector<std::uint32_t>> strip_members(const StreamJob& job) {
  const int mcu = job.pixels->channels == 3 && !job.coding.fullChroma ? 16 : 8;
  std::map<std::pair<int, int>, std::vector<std::uint32_t>> by_size;
  std::vector<std::vector<std::uint32_t>> out;
  for (int y = 0; y < job.grid.rows; ++y)
    for (int x = 0; x < job.grid.columns; ++x) {
      const auto t = std::uint32_t(y * job.grid.columns + x);
      if (!job.used[t]) continue;
      const int w = job.grid.w(x), h = job.grid.h(y);
      if (w % mcu || h % mcu) out.push_back({t});
      else by_size[{w, h}].push_back(t);
    }
  for (const auto& [size, tiles] : by_size) {
    const std::size_t per_strip = std::size_t(65535 / size.second);
    for (std::size_t first = 0; first < tiles.size(); first += per_strip)
      out.emplace_back(tiles.begin() + std::ptrdiff_t(first), tiles.begin() + std::ptrdiff_t(std::min(tiles.size(), first + per_strip)));
  }
  return out;
}

}  // namespace

std::vector<StreamStep> stream_order(const std::vector<std::vector<std::uint32_t>>& prefix_bytes, const std::vector<std::vector<double>>& prefix_errors,
                                     const std::vector<double>& fallback, const std::vector<std::uint8_t>& used) {
  struct Ranked {
    double gain;
    StreamStep step;
  };
  std::vector<Ranked> ranked;
  for (std::uint32_t t = 0; t < used.size(); ++t) {
    if (!used[t]) continue;
    struct Point {
      double bytes, error;
      std::uint32_t scans;
    };
    // Errors as the tables store them (float32), so that a reader's gains, computed from the tables,
    // fall in this order exactly: a step's gain is a difference of two errors, which rounding can move
    // by far more than the errors' own relative precision.
    auto stored = [](double e) { return double(float(e)); };
    std::vector<Point> hull{{0.0, stored(fallback[t]), 0}};
    auto gain = [](const Point& a, const Point& b) { return (a.error - b.error) / (b.bytes - a.bytes); };
    for (std::size_t k = 0; k < prefix_bytes[t].size(); ++k) {
      const Point q{double(prefix_bytes[t][k]), stored(prefix_errors[t][k]), std::uint32_t(k + 1)};
      if (q.error >= hull.back().error || q.bytes <= hull.back().bytes) continue;
      while (hull.size() >= 2 && gain(hull[hull.size() - 2], hull.back()) <= gain(hull.back(), q)) hull.pop_back();
      hull.push_back(q);
    }
    for (std::size_t k = 1; k < hull.size(); ++k)
      ranked.push_back({gain(hull[k - 1], hull[k]), {t, hull[k].scans, std::uint32_t(hull[k].bytes - hull[k - 1].bytes), hull[k].error}});
  }
  // A tile's own steps fall in gain, so a stable sort keeps each tile's scans in order.
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) { return a.gain > b.gain; });
  std::vector<StreamStep> out;
  out.reserve(ranked.size());
  for (const Ranked& r : ranked) out.push_back(r.step);
  return out;
}

std::vector<std::uint8_t> ProgressiveStream::tile_prefix(std::uint32_t tile, std::uint32_t scans) const {
  return progressive_prefix(strips.at(stripOf.at(tile)), slotOf[tile], scans);
}

ProgressiveStream build_progressive_stream(const StreamJob& job) {
  const Pixels& px = *job.pixels;
  const std::size_t tiles = std::size_t(job.grid.count()), c = std::size_t(px.channels);
  ProgressiveStream s;
  s.stripOf.assign(tiles, ~0u);
  s.slotOf.assign(tiles, ~0u);
  s.prefixBytes.resize(tiles);
  s.prefixErrors.resize(tiles);
  const auto members = strip_members(job);
  s.strips.resize(members.size());
  const int threads = hardware_threads(job.threads);
  // Strips side by side, then every prefix of every tile decoded and measured side by side.
  auto origin = [&](std::uint32_t t) {
    const int x = int(t) % job.grid.columns, y = int(t) / job.grid.columns;
    return px.data.data() + (std::size_t(job.grid.y0(y)) * std::size_t(px.width) + std::size_t(job.grid.x0(x))) * c;
  };
  std::atomic<std::size_t> next{0};
  run_side_by_side(std::size_t(std::min<int>(threads, int(std::max<std::size_t>(1, members.size())))), [&](std::size_t) {
    for (std::size_t i; (i = next++) < members.size();) {
      std::vector<const std::uint8_t*> origins;
      for (const std::uint32_t t : members[i]) origins.push_back(origin(t));
      const int x = int(members[i][0]) % job.grid.columns, y = int(members[i][0]) / job.grid.columns;
      s.strips[i] = encode_progressive_strip(origins, job.grid.w(x), job.grid.h(y), px.width * px.channels, px.channels, job.coding);
    }
  });
  std::vector<std::uint32_t> order;
  for (std::size_t i = 0; i < members.size(); ++i)
    for (std::size_t k = 0; k < members[i].size(); ++k) {
      s.stripOf[members[i][k]] = std::uint32_t(i);
      s.slotOf[members[i][k]] = std::uint32_t(k);
      order.push_back(members[i][k]);
    }
  next = 0;
  run_side_by_side(std::size_t(threads), [&](std::size_t) {
    JpegDecoder decoder;
    RectangleError error(px, *job.weights);
    for (std::size_t i; (i = next++) < order.size();) {
      const std::uint32_t t = order[i];
      const ProgressiveStrip& strip = s.strips[s.stripOf[t]];
      const int x = int(t) % job.grid.columns, y = int(t) / job.grid.columns;
      error.select(job.grid.x0(x), job.grid.y0(y), job.grid.w(x), job.grid.h(y));
      std::uint32_t bytes = 0;
      for (std::size_t k = 0; k < strip.scanMarkers.size(); ++k) {
        bytes += std::uint32_t(strip.data[s.slotOf[t]][k].size());
        int w = 0, h = 0;
        const std::vector<std::uint8_t>& decoded = decoder.decode(s.tile_prefix(t, std::uint32_t(k + 1)), px.channels, w, h);
        if (w != job.grid.w(x) || h != job.grid.h(y)) throw std::runtime_error("a progressive tile decoded to the wrong size");
        s.prefixBytes[t].push_back(bytes);
        s.prefixErrors[t].push_back(error(decoded.data()));
      }
    }
  });

  s.steps = stream_order(s.prefixBytes, s.prefixErrors, job.fallbackDistortions, job.used);
  return s;
}

StreamFile stream_file(const ProgressiveStream& stream, const std::string& uri) {
  StreamFile f;
  ProgressiveTiles& r = f.record;
  r.uri = uri;
  const std::size_t tiles = stream.stripOf.size();
  r.scans = stream.strips.empty() ? 1 : std::uint32_t(stream.strips[0].scanMarkers.size());
  auto append = [&](const std::vector<std::uint8_t>& b) {
    const ByteRange range{f.bytes.size(), b.size()};
    f.bytes.insert(f.bytes.end(), b.begin(), b.end());
    return range;
  };
  for (const ProgressiveStrip& strip : stream.strips) {
    if (strip.scanMarkers.size() != r.scans) throw std::logic_error("progressive strips with different scan counts");
    StreamStrip s;
    s.frame = append(strip.frame);
    for (const auto& m : strip.scanMarkers) s.scanMarkers.push_back(append(m));
    r.strips.push_back(std::move(s));
  }
  r.headerLength = f.bytes.size();
  ProgressiveTables& t = f.tables;
  t.tileStrips.assign(tiles, 255);
  t.scanSizes.assign(tiles * r.scans, 0);
  for (std::size_t i = 0; i < tiles; ++i) {
    if (stream.stripOf[i] == ~0u) continue;
    t.tileStrips[i] = std::uint8_t(stream.stripOf[i]);
    const auto& data = stream.strips[stream.stripOf[i]].data[stream.slotOf[i]];
    for (std::size_t k = 0; k < r.scans; ++k) t.scanSizes[i * r.scans + k] = std::uint32_t(data[k].size());
  }
  std::vector<std::uint32_t> have(tiles, 0);
  for (const StreamStep& step : stream.steps) {
    const auto& data = stream.strips[stream.stripOf[step.tile]].data[stream.slotOf[step.tile]];
    for (std::uint32_t k = have[step.tile]; k < step.scans; ++k) append(data[k]);
    have[step.tile] = step.scans;
    t.steps.push_back(std::uint16_t(step.tile));
    t.steps.push_back(std::uint16_t(step.scans));
    t.stepDistortions.push_back(float(step.distortion));
  }
  r.stepCount = std::uint32_t(stream.steps.size());
  r.byteLength = f.bytes.size();
  return f;
}

}  // namespace texmesh
