// HTTP/HTTPS through libcurl: one easy handle for the whole session (keep-alive), a per-request time
// limit from the caller's deadline, a stall limit, an early end for a transfer whose rate so far cannot
// bring the rest by the deadline (a server dripping bytes included), a cap at the declared size, and Range
// requests whose refusal (a 200 with the whole file) is noticed on the first bytes and abandoned rather
// than downloaded. The client trusts no server: URIs are confined to the bundle's folder, and redirects
// are followed only within the bundle's origin (scheme, host and port), at most kMaxRedirects of them.
#include <curl/curl.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "texmesh/bundle_uri.h"
#include "texmesh/transport.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxRedirects = 5;
// A response whose size the bundle does not declare (the core file itself) is cut off here: no core needs
// more, and an endless body must not take the machine's memory.
constexpr std::uint64_t kMaxUndeclaredBytes = std::uint64_t(1) << 30;

// "scheme://host:port" of an absolute URL, lowercased (what a redirect may not leave).
std::string origin_of(const std::string& url) {
  const auto scheme_end = url.find("://");
  if (scheme_end == std::string::npos) return {};
  std::string origin = url.substr(0, url.find('/', scheme_end + 3));
  for (char& c : origin) c = char(std::tolower(static_cast<unsigned char>(c)));
  return origin;
}

struct Receiver {
  std::vector<std::uint8_t>* bytes;
  CURL* curl;
  bool range_requested;
  std::uint64_t expected;  // 0 = unknown
  double stall_timeout;
  Clock::time_point deadline;
  bool give_up_early;
  const std::function<bool()>* cancelled;
  Clock::time_point start = Clock::now();
  bool range_refused = false, stalled = false, hopeless = false, oversized = false, interrupted = false;
  curl_off_t last_bytes = -1;
  Clock::time_point last_progress = Clock::now();
};

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// libcurl's own low-speed limit averages over a window of several seconds, so a server that sends half a
// tile and falls silent would hold the client far longer than the stall timeout: watch the bytes here.
int on_progress(void* user, curl_off_t total, curl_off_t received, curl_off_t, curl_off_t) {
  auto* r = static_cast<Receiver*>(user);
  const auto now = Clock::now();
  if (*r->cancelled && (*r->cancelled)()) {
    r->interrupted = true;
    return 1;
  }
  // Whether the rest can come by the deadline at the rate seen so far.
  const std::uint64_t whole = r->expected ? r->expected : total > 0 ? std::uint64_t(total) : 0;
  const double elapsed = seconds_between(r->start, now);
  if (r->give_up_early && whole > 0 && elapsed > kGiveUpGrace && std::uint64_t(received) < whole) {
    const double rate = double(received) / elapsed;
    const double left = seconds_between(now, r->deadline);
    r->hopeless = rate * left < double(whole - std::uint64_t(received));
    if (r->hopeless) return 1;
  }
  if (received != r->last_bytes) {
    r->last_bytes = received;
    r->last_progress = now;
    return 0;
  }
  r->stalled = seconds_between(r->last_progress, now) > r->stall_timeout;
  return r->stalled ? 1 : 0;
}

std::size_t on_data(char* data, std::size_t size, std::size_t n, void* user) {
  auto* r = static_cast<Receiver*>(user);
  if (r->range_requested && !r->range_refused) {
    long status = 0;
    curl_easy_getinfo(r->curl, CURLINFO_RESPONSE_CODE, &status);
    if (status == 200) {  // the server ignored Range: stop before the whole pack comes
      r->range_refused = true;
      return 0;
    }
  }
  if (r->bytes->size() + size * n > (r->expected ? r->expected : kMaxUndeclaredBytes)) {  // more than declared: never stored
    r->oversized = true;
    return 0;
  }
  r->bytes->insert(r->bytes->end(), data, data + size * n);
  return size * n;
}

class HttpTransport final : public Transport {
 public:
  HttpTransport(std::string base, const HttpOptions& o) : base_(std::move(base)), options_(o), start_(std::chrono::steady_clock::now()) {
    static const bool initialised = curl_global_init(CURL_GLOBAL_DEFAULT) == CURLE_OK;
    if (!initialised) throw UserError("libcurl cannot be initialised");
    curl_ = curl_easy_init();
    if (!curl_) throw UserError("libcurl: no handle");
    if (!base_.empty() && base_.back() != '/') base_ += '/';
  }
  ~HttpTransport() override { curl_easy_cleanup(curl_); }

  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected_size, bool give_up_early) override {
    FetchResult r;
    const double t0 = now();
    const double budget = deadline - t0;
    if (budget <= 0) {
      r.error = "timed out";
      return r;
    }
    if (const std::string problem = relative_uri_problem(uri); !problem.empty()) {
      r.error = "refused: " + problem;
      return r;
    }
    const std::uint64_t expected = range ? range->length : expected_size;
    const auto clock_deadline = std::isfinite(budget) ? Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget))
                                                      : Clock::time_point::max();
    Receiver rx{&r.bytes, curl_, range.has_value(), expected, options_.stallTimeout, clock_deadline, give_up_early, &options_.cancelled};
    std::string url = base_ + uri;
    const std::string range_text = range ? std::to_string(range->offset) + "-" + std::to_string(range->offset + range->length - 1) : "";
    CURLcode rc = CURLE_OK;
    long status = 0;
    // Redirects by hand: libcurl would follow them to any host and port.
    for (int hop = 0;; ++hop) {
      r.bytes.clear();  // a redirect's own body
      curl_easy_reset(curl_);  // keeps the connection cache: keep-alive survives
      curl_easy_setopt(curl_, CURLOPT_URL, url.c_str());
      curl_easy_setopt(curl_, CURLOPT_WRITEFUNCTION, on_data);
      curl_easy_setopt(curl_, CURLOPT_WRITEDATA, &rx);
      curl_easy_setopt(curl_, CURLOPT_NOSIGNAL, 1L);
      curl_easy_setopt(curl_, CURLOPT_PROTOCOLS_STR, "http,https");
      curl_easy_setopt(curl_, CURLOPT_CONNECTTIMEOUT_MS, long(options_.connectTimeout * 1000));
      curl_easy_setopt(curl_, CURLOPT_NOPROGRESS, 0L);
      curl_easy_setopt(curl_, CURLOPT_XFERINFOFUNCTION, on_progress);
      curl_easy_setopt(curl_, CURLOPT_XFERINFODATA, &rx);
      if (std::isfinite(budget)) curl_easy_setopt(curl_, CURLOPT_TIMEOUT_MS, std::max(1L, long((deadline - now()) * 1000)));
      if (range) curl_easy_setopt(curl_, CURLOPT_RANGE, range_text.c_str());
      rc = curl_easy_perform(curl_);
      curl_easy_getinfo(curl_, CURLINFO_RESPONSE_CODE, &status);
      char* target = nullptr;
      if (rc != CURLE_OK || status < 300 || status >= 400 || curl_easy_getinfo(curl_, CURLINFO_REDIRECT_URL, &target) != CURLE_OK || !target) break;
      if (origin_of(target) != origin_of(base_)) {
        r.error = "refused: a redirect to " + std::string(target) + " leaves the bundle's origin " + origin_of(base_);
        r.bytes.clear();
        return r;
      }
      if (hop == kMaxRedirects) {
        r.error = "more than " + std::to_string(kMaxRedirects) + " redirects";
        r.bytes.clear();
        return r;
      }
      url = target;
    }
    r.seconds = now() - t0;
    if (rx.range_refused) {
      r.rangeHonoured = false;
      r.error = "range not honoured";
      r.bytes.clear();
      return r;
    }
    if (rc != CURLE_OK) {
      r.error = rx.interrupted  ? std::string("interrupted")
                : rx.hopeless  ? std::string("timed out: too slow to finish by the deadline")
                : rx.oversized ? (expected ? "longer than the declared " + std::to_string(expected) + " bytes" : std::string("longer than 1 GiB, with no declared size"))
                : rx.stalled   ? std::string("stalled: no bytes within the stall timeout")
                : rc == CURLE_OPERATION_TIMEDOUT ? "timed out" : std::string(curl_easy_strerror(rc));
      const bool answering = range ? status == 206 : status >= 200 && status < 300;
      if ((rx.hopeless || rc == CURLE_OPERATION_TIMEDOUT) && answering) r.cutShort = std::move(r.bytes);
      r.bytes.clear();
      return r;
    }
    if (status < 200 || status >= 300) {
      r.error = "HTTP " + std::to_string(status);
      r.bytes.clear();
      return r;
    }
    if (!range && expected && r.bytes.size() != expected) {
      r.error = "short answer: " + std::to_string(r.bytes.size()) + " of the declared " + std::to_string(expected) + " bytes";
      r.bytes.clear();
      return r;
    }
    if (range && (status != 206 || r.bytes.size() != range->length)) {
      r.error = status == 206 ? "short range" : "range not honoured";
      r.rangeHonoured = status == 206;
      r.bytes.clear();
      return r;
    }
    r.ok = true;
    return r;
  }

  double now() const override { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  void wait(double seconds) override { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }
  std::string location(const std::string& uri) const override { return base_ + uri; }

 private:
  std::string base_;
  HttpOptions options_;
  CURL* curl_ = nullptr;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::unique_ptr<Transport> make_http_transport(const std::string& base_url, const HttpOptions& options) {
  if (base_url.rfind("http://", 0) != 0 && base_url.rfind("https://", 0) != 0)
    throw UserError("'" + base_url + "' is not an http:// or https:// URL");
  return std::make_unique<HttpTransport>(base_url, options);
}

}  // namespace texmesh
