// The core texture's reduction (issue 14, item 3): texmesh's (whole factors a box, others a widened cubic)
// against OpenImageIO's default (Lanczos-3, what convert used before) and against one TurboJPEG decode of
// the source, interleaved in one process; and what each reduction costs the picture as the client shows it
// (scaled back up bilinearly, PSNR against the source).
//   bench_resize SIDE IMAGE...   reduce each image so its longer side is SIDE (convert's default: 1024)
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness.h"
#include "texmesh/image_io.h"
#include "texmesh/image_scale.h"
#include "texmesh/jpeg_codec.h"

namespace {

using namespace texmesh;

Pixels lanczos(const Pixels& in, int width, int height) {
  Pixels out{width, height, in.channels, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * std::size_t(in.channels))};
  const OIIO::ImageBuf src(OIIO::ImageSpec(in.width, in.height, in.channels, OIIO::TypeDesc::UINT8), const_cast<std::uint8_t*>(in.data.data()));
  OIIO::ImageBuf dst(OIIO::ImageSpec(width, height, in.channels, OIIO::TypeDesc::UINT8), out.data.data());
  if (!OIIO::ImageBufAlgo::resize(dst, src)) std::abort();
  return out;
}

double psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.size(); ++i) se += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
  return 10 * std::log10(255.0 * 255.0 / std::max(se / double(a.size()), 1e-12));
}

double shown_psnr(const Pixels& reduced, const Pixels& source) {
  return psnr(scale_bilinear(reduced.data, reduced.width, reduced.height, reduced.channels, source.width, source.height), source.data);
}

}  // namespace

static int run_benchmark(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_resize SIDE IMAGE...\n");
    return 2;
  }
  const int side = std::atoi(argv[1]);
  std::printf("| image | source | texmesh (ms) | Lanczos (ms) | TurboJPEG decode (ms) | texmesh / decode | Lanczos / decode | shown PSNR texmesh / Lanczos (dB) | peak RSS texmesh / Lanczos (MB) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 2; i < argc; ++i) {
    Pixels source = load_pixels(probe_image(argv[i], argv[i], 0));
    if (source.channels != 3) continue;  // the bench compares RGB textures
    const std::vector<std::uint8_t> jpeg = JpegEncoder().encode({source.data.data(), source.width, source.height, source.width * 3, 3}, 90);
    const Pixels box = resize_to_fit(source, side);
    const Pixels reference = lanczos(source, box.width, box.height);
    JpegDecoder decoder;
    // OpenImageIO's Lanczos runs on a pool whose threads spin for a while after it returns, on every core:
    // interleaved with it, the reduction and the decode measured the spinning (the reduction up to 2x).
    // So the two compared are interleaved with each other, and Lanczos is timed apart.
    auto m = bench::measure({{"box", [&] { (void)resize_to_fit(source, side); }},
                             {"decode", [&] {
                                int w = 0, h = 0;
                                (void)decoder.decode(jpeg, 3, w, h);
                              }}},
                            15);
    m.insert(m.begin() + 1, bench::measure({{"lanczos", [&] { (void)lanczos(source, box.width, box.height); }}}, 5).front());
    const std::string name = std::string(argv[i]).substr(std::string(argv[i]).find_last_of('/') + 1);
    std::printf("| %s | %dx%d | %.1f | %.1f | %.1f | %.2fx | %.2fx | %.2f / %.2f | %.0f / %.0f |\n", name.c_str(), source.width, source.height,
                1e3 * m[0].medianSeconds, 1e3 * m[1].medianSeconds, 1e3 * m[2].medianSeconds, m[0].medianSeconds / m[2].medianSeconds,
                m[1].medianSeconds / m[2].medianSeconds, shown_psnr(box, source), shown_psnr(reference, source), m[0].peakRssMB, m[1].peakRssMB);
  }
  return 0;
}

int main(int argc, char** argv) {
  return texmesh::bench::guarded_main("bench_resize", [&] { return run_benchmark(argc, argv); });
}
