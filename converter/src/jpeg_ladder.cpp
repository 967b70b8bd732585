#include "jpeg_ladder.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "file_bytes.h"
#include "parallel.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// Thousands of small files: plain POSIX calls, without a stream object per file.
void write_file(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0;
  for (std::size_t done = 0; ok && done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) ok = false;
    else done += std::size_t(n);
  }
  if (fd >= 0 && ::close(fd) != 0) ok = false;
  if (!ok) throw UserError(path.string() + ": cannot write tile");
}

// A tile-sized block in the tile's mean colour: what an unused tile is stored as.
std::vector<std::uint8_t> flat_tile(const Pixels& px, const TileGrid& g, int x, int y) {
  const int c = px.channels, w = g.w(x), h = g.h(y);
  double sum[3] = {0, 0, 0};
  for (int yy = 0; yy < h; ++yy)
    for (int xx = 0; xx < w; ++xx)
      for (int k = 0; k < c; ++k)
        sum[k] += px.data[(std::size_t(g.y0(y) + yy) * std::size_t(px.width) + std::size_t(g.x0(x) + xx)) * std::size_t(c) + std::size_t(k)];
  std::vector<std::uint8_t> block(std::size_t(w) * std::size_t(h) * std::size_t(c));
  for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<std::uint8_t>(sum[i % std::size_t(c)] / (double(w) * h) + 0.5);
  return block;
}

// The tile at (x, y) as the encoder reads it: the texture's texels when used, else a flat block.
JpegImage tile_image(const LadderJob& job, const std::vector<std::uint8_t>& flat, int x, int y) {
  const Pixels& px = *job.pixels;
  const TileGrid& g = job.grid;
  JpegImage image;
  image.width = g.w(x);
  image.height = g.h(y);
  image.channels = px.channels;
  if (job.used[std::size_t(y * g.columns + x)]) {
    image.pixels = px.data.data() + (std::size_t(g.y0(y)) * std::size_t(px.width) + std::size_t(g.x0(x))) * std::size_t(px.channels);
    image.pitch = px.width * px.channels;
  } else {
    image.pixels = flat.data();
    image.pitch = image.width * px.channels;
  }
  return image;
}

// Where a measured tile's figures go: its distortion and the fingerprint of the stream it was measured on;
// and the worker's meter, its rectangle the tile's.
struct Measured {
  double* distortion;
  std::uint64_t* fingerprint;
  RectangleError* error;
};

// The tile whose planes the encoder holds (load_planes) at one quality, split from its tables. With
// `measured` (for a used tile), what the quality costs the picture: the tile decoded as a client
// splices it, against the source.
JpegParts encode_tile(JpegEncoder& encoder, JpegDecoder& decoder, const LadderJob& job, int x, int y, int q, std::optional<Measured> measured) {
  JpegParts parts = split_jpeg_tables(encoder.encode_planes(q));
  if (measured) {
    const std::vector<std::uint8_t> stream = splice_jpeg_tables(parts.tables, parts.tile);
    int dw = 0, dh = 0;
    const std::vector<std::uint8_t>& decoded = decoder.decode(stream, job.pixels->channels, dw, dh);
    if (dw != job.grid.w(x) || dh != job.grid.h(y)) throw std::runtime_error("a tile decoded to the wrong size");
    *measured->distortion = (*measured->error)(decoded.data());
    *measured->fingerprint = stream_fingerprint(stream);
  }
  return parts;
}

// The slots of tile t at quality index qi when it is measured: used, and the job has weights.
std::optional<Measured> measured_slots(const LadderJob& job, LadderResult& result, std::size_t qi, std::size_t t, std::size_t tiles,
                                       std::optional<RectangleError>& error) {
  if (!job.weights || !job.used[t]) return std::nullopt;
  return Measured{&result.distortions[qi * tiles + t], &result.decodedStreams[qi * tiles + t], &*error};
}

// Every file goes where the bundle's URI templates say a client will look for it.
fs::path place(const LadderJob& job, const std::string& uri_template, int q, int x, int y) {
  return job.folder / expand_uri_template(uri_template, q, std::uint32_t(x), std::uint32_t(y));
}

}  // namespace

LadderResult encode_ladder(const LadderJob& job, Progress& progress) {
  const Pixels& px = *job.pixels;
  const TileGrid& g = job.grid;
  const std::size_t tiles = std::size_t(g.count()), qualities = job.qualities.size();
  LadderResult result;
  std::vector<std::uint32_t>& sizes = result.sizes;
  sizes.assign(qualities * tiles, 0);
  if (job.weights) {
    result.distortions.assign(qualities * tiles, 0.0);
    result.decodedStreams.assign(qualities * tiles, 0);
  }
  std::vector<std::vector<std::uint8_t>> flat(tiles);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.columns; ++x)
      if (!job.used[std::size_t(y * g.columns + x)]) flat[std::size_t(y * g.columns + x)] = flat_tile(px, g, x, y);
  for (int q : job.qualities) {
    fs::create_directories(place(job, job.tablesUri, q, 0, 0).parent_path());
    if (job.separateFiles) fs::create_directories(place(job, job.tileUri, q, 0, 0).parent_path());
    if (job.packs) fs::create_directories(place(job, job.packUri, q, 0, 0).parent_path());
  }

  // A work item is one row of tiles at every quality: a tile's texels stay in cache while all its
  // qualities are encoded. Rows finish out of order; each quality's pack takes them in row order.
  struct PackState {
    std::mutex lock;
    std::vector<std::vector<std::uint8_t>> rows;  // finished rows waiting for their turn
    std::vector<bool> ready;
    int next_row = 0;
    std::ofstream out;
    std::vector<std::uint8_t> tables;
  };
  std::vector<PackState> packs(qualities);
  for (std::size_t qi = 0; qi < qualities; ++qi) {
    packs[qi].rows.resize(std::size_t(g.rows));
    packs[qi].ready.assign(std::size_t(g.rows), false);
    if (job.packs) packs[qi].out.open(place(job, job.packUri, job.qualities[qi], 0, 0), std::ios::binary);
  }
  std::atomic<int> next_row{0};
  std::atomic<std::size_t> tiles_done{0};
  std::atomic<bool> stop{false};
  std::mutex error_lock;
  std::string error;

  auto worker = [&]() {
    try {
      JpegEncoder encoder;
      JpegDecoder decoder;
      std::optional<RectangleError> tile_error;
      if (job.weights) tile_error.emplace(px, *job.weights);
      std::vector<std::vector<std::uint8_t>> row_bytes(qualities);
      for (;;) {
        const WorkerTurn turn(job.limit);  // taken before the row, so that a waiting worker holds none back
        const int y = next_row++;
        if (y >= g.rows || stop) break;
        for (auto& r : row_bytes) r.clear();
        for (int x = 0; x < g.columns && !stop; ++x) {
          const std::size_t t = std::size_t(y * g.columns + x);
          encoder.load_planes(tile_image(job, flat[t], x, y));
          if (tile_error && job.used[t]) tile_error->select(g.x0(x), g.y0(y), g.w(x), g.h(y));
          for (std::size_t qi = 0; qi < qualities; ++qi) {
            const int q = job.qualities[qi];
            const JpegParts parts = encode_tile(encoder, decoder, job, x, y, q, measured_slots(job, result, qi, t, tiles, tile_error));
            {
              std::lock_guard<std::mutex> guard(packs[qi].lock);
              if (packs[qi].tables.empty()) {
                packs[qi].tables = parts.tables;
                write_file(place(job, job.tablesUri, q, 0, 0), parts.tables);
              } else if (packs[qi].tables != parts.tables) {
                throw std::runtime_error("tiles of quality " + std::to_string(q) + " do not share their JPEG tables");
              }
            }
            if (job.separateFiles) write_file(place(job, job.tileUri, q, x, y), parts.tile);
            sizes[qi * tiles + t] = static_cast<std::uint32_t>(parts.tile.size());
            if (job.packs) row_bytes[qi].insert(row_bytes[qi].end(), parts.tile.begin(), parts.tile.end());
            ++tiles_done;
          }
        }
        if (!job.packs) continue;
        for (std::size_t qi = 0; qi < qualities; ++qi) {
          PackState& p = packs[qi];
          std::lock_guard<std::mutex> guard(p.lock);
          p.rows[std::size_t(y)] = std::move(row_bytes[qi]);
          row_bytes[qi] = {};
          p.ready[std::size_t(y)] = true;
          while (p.next_row < g.rows && p.ready[std::size_t(p.next_row)]) {
            auto& r = p.rows[std::size_t(p.next_row)];
            p.out.write(reinterpret_cast<const char*>(r.data()), std::streamsize(r.size()));
            r.clear();
            r.shrink_to_fit();
            ++p.next_row;
          }
        }
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> guard(error_lock);
      if (error.empty()) error = e.what();
      stop = true;
    }
  };

  progress.begin("encoding tiles", qualities * tiles);
  // The calling thread reports progress (progress is not thread-safe) and wakes when the last worker ends,
  // not at the next poll.
  std::mutex wake_lock;
  std::condition_variable wake;
  int running = hardware_threads(job.threads);
  std::vector<std::thread> pool;
  for (int i = running; i > 0; --i)
    pool.emplace_back([&] {
      worker();
      std::lock_guard<std::mutex> guard(wake_lock);
      if (--running == 0) wake.notify_all();
    });
  try {
    std::unique_lock<std::mutex> lock(wake_lock);
    while (running > 0) {
      wake.wait_for(lock, std::chrono::milliseconds(100));
      lock.unlock();
      progress.advance(tiles_done);
      lock.lock();
    }
  } catch (...) {  // cancelled: let the workers finish their tile and stop
    stop = true;
    for (auto& t : pool) t.join();
    throw;
  }
  for (auto& t : pool) t.join();
  if (!error.empty()) throw UserError("encoding tiles: " + error);
  for (auto& p : packs)
    if (job.packs && !p.out) throw UserError("cannot write a tile pack");
  progress.end();
  return result;
}

void encode_more_tiles(const LadderJob& job, const std::vector<std::size_t>& now_used, LadderResult& result, Progress& progress) {
  const TileGrid& g = job.grid;
  const std::size_t tiles = std::size_t(g.count());
  progress.begin("encoding tiles (coarser levels)", now_used.size() * job.qualities.size());
  JpegEncoder encoder;
  JpegDecoder decoder;
  std::optional<RectangleError> tile_error;
  if (job.weights) tile_error.emplace(*job.pixels, *job.weights);
  const std::vector<std::uint32_t> old_sizes = result.sizes;
  std::uint64_t done = 0;
  for (std::size_t qi = 0; qi < job.qualities.size(); ++qi) {
    const int q = job.qualities[qi];
    const std::vector<std::uint8_t> tables = read_whole_file(place(job, job.tablesUri, q, 0, 0));
    std::vector<std::vector<std::uint8_t>> fresh(tiles);
    for (std::size_t t : now_used) {
      const int x = int(t % std::size_t(g.columns)), y = int(t / std::size_t(g.columns));
      encoder.load_planes(tile_image(job, {}, x, y));
      if (tile_error && job.used[t]) tile_error->select(g.x0(x), g.y0(y), g.w(x), g.h(y));
      JpegParts parts = encode_tile(encoder, decoder, job, x, y, q, measured_slots(job, result, qi, t, tiles, tile_error));
      if (parts.tables != tables) throw UserError("encoding tiles: tiles of quality " + std::to_string(q) + " do not share their JPEG tables");
      if (job.separateFiles) write_file(place(job, job.tileUri, q, x, y), parts.tile);
      result.sizes[qi * tiles + t] = static_cast<std::uint32_t>(parts.tile.size());
      fresh[t] = std::move(parts.tile);
      progress.advance(++done);
    }
    if (!job.packs) continue;
    // The pack again, the new tiles in their places, every other tile's bytes as they were.
    const fs::path pack_file = place(job, job.packUri, q, 0, 0);
    const std::vector<std::uint8_t> old_pack = read_whole_file(pack_file);
    std::vector<std::uint8_t> pack;
    std::size_t offset = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      const std::size_t length = old_sizes[qi * tiles + t];
      if (offset + length > old_pack.size()) throw UserError(pack_file.string() + ": shorter than its tiles");
      if (!fresh[t].empty()) pack.insert(pack.end(), fresh[t].begin(), fresh[t].end());
      else pack.insert(pack.end(), old_pack.begin() + std::ptrdiff_t(offset), old_pack.begin() + std::ptrdiff_t(offset + length));
      offset += length;
    }
    write_file(pack_file, pack);
  }
  progress.end();
}

}  // namespace texmesh
