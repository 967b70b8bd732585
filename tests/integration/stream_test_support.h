// What the streaming integration tests share: a transport to wrap with faults, and PSNR of 8-bit pixels.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "texmesh/transport.h"

namespace texmesh::test {

// A transport that passes everything to `inner` but what a subclass changes in fetch.
class WrappedTransport : public Transport {
 public:
  explicit WrappedTransport(std::unique_ptr<Transport> inner) : inner_(std::move(inner)) {}
  double now() const override { return inner_->now(); }
  void wait(double seconds) override { inner_->wait(seconds); }
  std::string location(const std::string& uri) const override { return inner_->location(uri); }

 protected:
  std::unique_ptr<Transport> inner_;
};

// Peak signal-to-noise ratio of two equally long 8-bit buffers, in dB.
inline double psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.size(); ++i) se += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
  return 10 * std::log10(255.0 * 255.0 / std::max(se / double(a.size()), 1e-12));
}

}  // namespace texmesh::test
