// The two transports over local files: as fast as the disk, or paced by a bandwidth trace.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "texmesh/bundle_uri.h"
#include "texmesh/transport.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// The file's bytes, or an error; URIs are confined to the bundle folder.
FetchResult read_local(const fs::path& folder, const std::string& uri, std::optional<ByteRange> range, std::uint64_t expected) {
  FetchResult r;
  if (const std::string problem = relative_uri_problem(uri); !problem.empty()) {
    r.error = "refused: " + problem;
    return r;
  }
  const fs::path file = folder / uri_path(uri);
  if (const std::string problem = confined_file_problem(folder, file); !problem.empty()) {
    r.error = problem == "not found" ? problem : "refused: '" + uri + "' " + problem;
    return r;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    r.error = "not found";
    return r;
  }
  in.seekg(0, std::ios::end);
  const auto size = std::uint64_t(in.tellg());
  std::uint64_t offset = 0, length = size;
  if (range) {
    if (range->offset > size || range->length > size - range->offset) {
      r.error = "range outside the file";
      return r;
    }
    offset = range->offset;
    length = range->length;
  } else if (expected && size != expected) {
    r.error = "the file is " + std::to_string(size) + " bytes, " + std::to_string(expected) + " declared";
    return r;
  }
  r.bytes.resize(std::size_t(length));
  in.seekg(std::streamoff(offset));
  if (!in.read(reinterpret_cast<char*>(r.bytes.data()), std::streamsize(length))) {
    r.error = "read failed";
    return r;
  }
  r.ok = true;
  return r;
}

class LocalTransport final : public Transport {
 public:
  explicit LocalTransport(fs::path folder) : folder_(std::move(folder)), start_(std::chrono::steady_clock::now()) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double, std::uint64_t expected, bool) override {
    const double t0 = now();
    FetchResult r = read_local(folder_, uri, range, expected);
    r.seconds = now() - t0;
    return r;
  }
  double now() const override { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  void wait(double seconds) override { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }
  std::string location(const std::string& uri) const override { return (folder_ / uri).string(); }

 private:
  fs::path folder_;
  std::chrono::steady_clock::time_point start_;
};

class TraceTransport final : public Transport {
 public:
  TraceTransport(fs::path folder, BandwidthTrace trace, double offset, double latency)
      : folder_(std::move(folder)), trace_(std::move(trace)), offset_(offset), latency_(latency) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected, bool give_up_early) override {
    FetchResult r = read_local(folder_, uri, range, expected);
    const double start = clock_;
    // A missing file costs a round trip; a present one its bytes across the link.
    const double end = r.ok ? trace_.transfer_end(offset_ + clock_ + latency_, double(r.bytes.size())) - offset_ : clock_ + latency_;
    if (end > deadline) {
      clock_ = r.ok && give_up_early ? abandon_time(start, double(r.bytes.size()), deadline) : std::max(clock_, deadline);
      const bool early = clock_ < deadline;
      std::vector<std::uint8_t> came;
      if (r.ok) {
        const double got = std::clamp(trace_.bytes_between(offset_ + start + latency_, offset_ + clock_), 0.0, double(r.bytes.size()));
        came.assign(r.bytes.begin(), r.bytes.begin() + std::ptrdiff_t(got));
      }
      r = {};
      r.cutShort = std::move(came);
      r.error = early ? "timed out: too slow to finish by the deadline" : "timed out";
    } else {
      clock_ = end;
    }
    r.seconds = clock_ - start;
    return r;
  }
  double now() const override { return clock_; }
  void wait(double seconds) override { clock_ += seconds; }
  std::string location(const std::string& uri) const override { return (folder_ / uri).string() + " (paced by trace " + trace_.name() + ")"; }

 private:
  // When the HTTP client would give up on a transfer that ends after `deadline`: it watches the bytes as
  // they come and abandons the transfer once their rate cannot bring the rest in time (http_transport.cpp).
  double abandon_time(double start, double size, double deadline) const {
    constexpr double poll = 0.1;  // how often libcurl calls the HTTP client's progress check, about
    for (double t = start + kGiveUpGrace; t < deadline; t += poll) {
      const double received = std::max(0.0, trace_.bytes_between(offset_ + start + latency_, offset_ + t));
      const double rate = received / (t - start);
      if (received < size && rate * (deadline - t) < size - received) return t;
    }
    return std::max(start, deadline);
  }

  fs::path folder_;
  BandwidthTrace trace_;
  double offset_, latency_, clock_ = 0;
};

}  // namespace

std::unique_ptr<Transport> make_local_transport(const fs::path& folder) { return std::make_unique<LocalTransport>(folder); }

std::unique_ptr<Transport> make_trace_transport(const fs::path& folder, const BandwidthTrace& trace, double offset, double latency) {
  return std::make_unique<TraceTransport>(folder, trace, offset, latency);
}

}  // namespace texmesh
