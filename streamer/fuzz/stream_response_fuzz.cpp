// libFuzzer target: the streaming client's handling of what a server answers. A fake transport serves a
// real bundle (TEXMESH_FUZZ_BUNDLE) on a virtual clock, except that one request, chosen by the input's
// first byte, is answered with the rest of the input (or, by the second byte, fails, or ignores its
// Range): the core JSON, a buffer, a table range, a tables file or a tile may come back as anything. Any
// outcome but a result or a UserError is a bug.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "texmesh/progress.h"
#include "texmesh/stream_session.h"
#include "texmesh/transport.h"
#include "texmesh/user_error.h"

namespace {

namespace fs = std::filesystem;

class FuzzedTransport final : public texmesh::Transport {
 public:
  FuzzedTransport(fs::path folder, std::size_t corrupt, std::uint8_t mode, std::vector<std::uint8_t> body)
      : folder_(std::move(folder)), corrupt_(corrupt), mode_(mode), body_(std::move(body)) {}

  texmesh::FetchResult fetch(const std::string& uri, std::optional<texmesh::ByteRange> range, double deadline, std::uint64_t expected,
                             bool) override {
    texmesh::FetchResult r;
    std::vector<std::uint8_t> bytes;
    if (requests_++ == corrupt_) {
      if (mode_ & 1) {
        r.error = "connection reset";
        return r;
      }
      if (mode_ & 2) r.rangeHonoured = false;
      bytes = body_;
    } else {
      std::ifstream in(folder_ / uri, std::ios::binary);
      if (!in || uri.find("..") != std::string::npos) {
        r.error = "HTTP 404";
        return r;
      }
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      if (range) {
        const std::uint64_t from = std::min<std::uint64_t>(range->offset, bytes.size());
        const std::uint64_t to = std::min<std::uint64_t>(from + range->length, bytes.size());
        bytes = std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(from), bytes.begin() + std::ptrdiff_t(to));
      }
    }
    // What every transport promises: nothing past the declared size is stored, nothing after the deadline.
    if (expected && bytes.size() > expected) {
      r.error = "more bytes than declared";
      return r;
    }
    const double took = 0.005 + double(bytes.size()) / 2e6;
    if (clock_ + took > deadline) {
      clock_ = std::max(clock_, deadline);
      r.error = "timed out";
      return r;
    }
    clock_ += took;
    r.seconds = took;
    r.ok = r.rangeHonoured;
    if (r.ok) r.bytes = std::move(bytes);
    else r.error = "Range not honoured";
    return r;
  }
  double now() const override { return clock_; }
  void wait(double seconds) override { clock_ += seconds; }
  std::string location(const std::string& uri) const override { return uri; }

 private:
  fs::path folder_;
  std::size_t corrupt_;
  std::uint8_t mode_;
  std::vector<std::uint8_t> body_;
  std::size_t requests_ = 0;
  double clock_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path folder = std::getenv("TEXMESH_FUZZ_BUNDLE") ? fs::path(std::getenv("TEXMESH_FUZZ_BUNDLE")) : fs::path(".");
  static const std::string core = [] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.path().extension() == ".gltf" && e.path().filename().string().rfind("fuzz-", 0) != 0) return e.path().filename().string();
    std::abort();  // the fuzzer needs a bundle to serve
  }();
  if (size < 2) return 0;
  FuzzedTransport transport(folder, data[0], data[1], std::vector<std::uint8_t>(data + 2, data + size));
  texmesh::StreamOptions options;
  options.timeLimit = 10;
  texmesh::SilentProgress quiet;
  try {
    (void)texmesh::stream_bundle(transport, core, options, quiet);
  } catch (const texmesh::UserError&) {
  }
  return 0;
}
