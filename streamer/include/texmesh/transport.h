// How a streaming client gets a bundle's bytes: local files, HTTP/HTTPS from any static host (libcurl,
// keep-alive, Range requests when the server honours them), or local files paced by a bandwidth trace
// on a virtual clock (deterministic replay). The session above never knows which.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "texmesh/bandwidth_trace.h"
#include "texmesh/extension.h"  // ByteRange

namespace texmesh {

struct FetchResult {
  bool ok = false;
  std::vector<std::uint8_t> bytes;
  double seconds = 0;          // how long the request took, on the transport's clock
  bool rangeHonoured = true;   // false when a Range request was answered with the whole file (and abandoned)
  std::string error;           // when !ok: "HTTP 404", "timed out", "connection reset", ...
  // When the deadline (or the give-up rule) ended a successful answer early: the bytes that had come, in
  // order from the start of what was asked for (a client of the progressive stream keeps them).
  std::vector<std::uint8_t> cutShort;
};

// A transfer is judged hopeless (its rate so far cannot bring the rest by the deadline) only after this
// many seconds: the first round trips and TCP's slow start say little about the rate that follows.
inline constexpr double kGiveUpGrace = 0.5;

class Transport {
 public:
  virtual ~Transport() = default;
  // Fetches `uri` (relative to the bundle's folder), or a range of it; gives up at `deadline` seconds on
  // this transport's clock, and earlier when the bytes so far show that the rest cannot arrive by then.
  // `expected_size` (0 = unknown): the size the tables or `byteLength` declare; a response that grows past
  // it is refused before it is stored. `give_up_early` false: wait for the deadline itself (for the core,
  // without which there is nothing to show, on a link that may still recover).
  virtual FetchResult fetch(const std::string& uri, std::optional<ByteRange> range,
                            double deadline = std::numeric_limits<double>::infinity(), std::uint64_t expected_size = 0,
                            bool give_up_early = true) = 0;
  // Seconds since the transport was made.
  virtual double now() const = 0;
  // Lets `seconds` pass on this transport's clock (a retry's back-off).
  virtual void wait(double seconds) = 0;
  // Where `uri` is fetched from, for messages and reports: a path, a URL, or a path and its trace.
  virtual std::string location(const std::string& uri) const = 0;
};

// Bytes from files under `folder`, as fast as the disk gives them, time from a steady clock. A URI that
// leaves the folder (.., absolute, a symbolic link out) fails with a "refused" error, not a read.
std::unique_ptr<Transport> make_local_transport(const std::filesystem::path& folder);

struct HttpOptions {
  double connectTimeout = 10;  // seconds
  double stallTimeout = 5;     // a transfer moving no bytes for this long is abandoned
  std::function<bool()> cancelled;  // polled while bytes flow: true ends the transfer at once (Ctrl-C)
};
// `base_url` is the bundle folder's URL (ending in '/'). Throws UserError for an unusable URL.
std::unique_ptr<Transport> make_http_transport(const std::string& base_url, const HttpOptions& options = {});

// Bytes from `folder`; time from `trace` starting at `offset`, each request waiting `latency` first.
std::unique_ptr<Transport> make_trace_transport(const std::filesystem::path& folder, const BandwidthTrace& trace, double offset, double latency);

}  // namespace texmesh
