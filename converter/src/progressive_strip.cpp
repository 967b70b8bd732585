// Progressive tiles with shared Huffman tables, cut from one strip image (progressive_strip.h).
#include "progressive_strip.h"

#include <algorithm>
#include <csetjmp>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace texmesh {
namespace {

std::size_t segment_length(const std::vector<std::uint8_t>& j, std::size_t at) {
  if (at + 4 > j.size() || j[at] != 0xFF) throw std::runtime_error("progressive strip: marker expected at " + std::to_string(at));
  return std::size_t(j[at + 2]) << 8 | j[at + 3];
}

bool is_restart(std::uint8_t m) { return m >= 0xD0 && m <= 0xD7; }

// libjpeg reports errors by calling error_exit, which by default ends the process: here it jumps back
// to the caller's setjmp with the message kept, and warnings are ignored.
struct LibjpegErrors {
  jpeg_error_mgr manager{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {};
  jpeg_error_mgr* install() {
    jpeg_std_error(&manager);
    manager.error_exit = [](j_common_ptr c) {
      auto* self = reinterpret_cast<LibjpegErrors*>(c->err);  // manager is the first member
      (*c->err->format_message)(c, self->message);
      std::longjmp(self->jump, 1);
    };
    manager.output_message = [](j_common_ptr) {};
    return &manager;
  }
};

// The strip's markers and every scan's restart intervals, dealt out to the tiles in order.
ProgressiveStrip split_strip(const std::vector<std::uint8_t>& j, std::size_t tiles, int tile_height) {
  ProgressiveStrip s;
  s.tileHeight = tile_height;
  s.data.resize(tiles);
  std::size_t at = 2;  // after SOI
  for (;;) {
    const std::uint8_t m = j.at(at + 1);
    const std::size_t sof = at;
    at += 2 + segment_length(j, at);
    if (m == 0xC2) {
      s.frame.assign(j.begin(), j.begin() + std::ptrdiff_t(at));
      s.frame[sof + 5] = std::uint8_t(tile_height >> 8);
      s.frame[sof + 6] = std::uint8_t(tile_height);
      break;
    }
  }
  std::size_t markers = at;
  while (j.at(at + 1) != 0xD9) {
    const std::uint8_t m = j[at + 1];
    at += 2 + segment_length(j, at);
    if (m != 0xDA) continue;
    s.scanMarkers.emplace_back(j.begin() + std::ptrdiff_t(markers), j.begin() + std::ptrdiff_t(at));
    // Entropy-coded data up to the next marker that is not a restart; restarts part the intervals.
    std::vector<std::pair<std::size_t, std::size_t>> intervals;
    std::size_t start = at;
    for (;; ++at) {
      if (at + 1 >= j.size()) throw std::runtime_error("progressive strip: scan without an end");
      if (j[at] != 0xFF || j[at + 1] == 0x00) continue;
      intervals.emplace_back(start, at);
      if (!is_restart(j[at + 1])) break;
      start = at + 2;
      ++at;
    }
    if (intervals.size() % tiles) throw std::runtime_error("progressive strip: a scan's restart intervals do not divide among its tiles");
    const std::size_t per_tile = intervals.size() / tiles;
    for (std::size_t t = 0; t < tiles; ++t) {
      std::vector<std::uint8_t>& out = s.data[t].emplace_back();
      for (std::size_t r = 0; r < per_tile; ++r) {
        if (r) out.insert(out.end(), {0xFF, std::uint8_t(0xD0 + (r - 1) % 8)});
        const auto [b, e] = intervals[t * per_tile + r];
        out.insert(out.end(), j.begin() + std::ptrdiff_t(b), j.begin() + std::ptrdiff_t(e));
      }
    }
    markers = at;
  }
  return s;
}

}  // namespace

std::size_t ProgressiveStrip::sharedBytes() const {
  std::size_t n = frame.size();
  for (const auto& m : scanMarkers) n += m.size();
  return n;
}

std::vector<QuantTable> jpeg_quant_tables(const std::vector<std::uint8_t>& jpeg) {
  std::vector<QuantTable> out;
  jpeg_decompress_struct d{};
  LibjpegErrors err;
  d.err = err.install();
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&d);
    throw std::runtime_error(std::string("cannot read the JPEG's quantisation tables: ") + err.message);
  }
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, jpeg.data(), static_cast<unsigned long>(jpeg.size()));
  jpeg_read_header(&d, TRUE);
  for (int i = 0; i < NUM_QUANT_TBLS; ++i)
    if (d.quant_tbl_ptrs[i]) {
      out.resize(std::size_t(i) + 1);
      std::copy_n(d.quant_tbl_ptrs[i]->quantval, 64, out[std::size_t(i)].begin());
    }
  jpeg_destroy_decompress(&d);
  return out;
}

ProgressiveStrip encode_progressive_strip(const std::vector<const std::uint8_t*>& tiles, int width, int height, int pitch, int channels, const StripCoding& coding) {
  const int mcu = channels == 3 && !coding.fullChroma ? 16 : 8;
  const bool alone = tiles.size() == 1;
  if (tiles.empty() || (!alone && (width % mcu || height % mcu)) || std::size_t(height) * tiles.size() > 65535)
    throw std::runtime_error("progressive strip: tiles must be whole MCUs and the strip at most 65535 rows");
  jpeg_compress_struct c{};
  LibjpegErrors err;
  c.err = err.install();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  // Nothing with a destructor lives between here and the last libjpeg call: an error jumps back here.
  if (setjmp(err.jump)) {
    jpeg_destroy_compress(&c);
    std::free(out);
    throw std::runtime_error(std::string("progressive strip: ") + err.message);
  }
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = JDIMENSION(width);
  c.image_height = JDIMENSION(height * int(tiles.size()));
  c.input_components = channels;
  c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, coding.quality, TRUE);
  for (std::size_t i = 0; i < coding.tables.size() && i < 2; ++i) jpeg_add_quant_table(&c, int(i), coding.tables[i].data(), 100, TRUE);
  if (channels == 3 && coding.fullChroma) c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = 1;
  // One tile's MCUs: in a scan of one component a tile is then a whole number of intervals too.
  c.restart_interval = alone ? 0 : unsigned((width / mcu) * (height / mcu));
  const std::vector<jpeg_scan_info> script = strip_script(coding, channels);
  c.scan_info = script.data();
  c.num_scans = int(script.size());
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    const int y = int(c.next_scanline);
    JSAMPROW row = const_cast<JSAMPROW>(tiles[std::size_t(y / height)] + std::size_t(y % height) * std::size_t(pitch));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::vector<std::uint8_t> bytes;
  try {
    bytes.assign(out, out + size);
  } catch (...) {
    std::free(out);
    throw;
  }
  std::free(out);
  return split_strip(bytes, tiles.size(), height);
}

std::vector<std::uint8_t> progressive_prefix(const ProgressiveStrip& strip, std::size_t tile, std::size_t scans) {
  std::vector<std::uint8_t> out = strip.frame;
  for (std::size_t k = 0; k < scans && k < strip.scanMarkers.size(); ++k) {
    out.insert(out.end(), strip.scanMarkers[k].begin(), strip.scanMarkers[k].end());
    out.insert(out.end(), strip.data[tile][k].begin(), strip.data[tile][k].end());
  }
  out.insert(out.end(), {0xFF, 0xD9});
  return out;
}

namespace {

jpeg_scan_info scan(std::initializer_list<int> components, int first, int last, int high, int low) {
  jpeg_scan_info s{};
  s.comps_in_scan = int(components.size());
  int k = 0;
  for (int c : components) s.component_index[k++] = c;
  s.Ss = first;
  s.Se = last;
  s.Ah = high;
  s.Al = low;
  return s;
}

}  // namespace

std::vector<jpeg_scan_info> strip_script(const StripCoding& coding, int channels) {
  return coding.script.empty() ? low_frequencies_first_script(channels) : coding.script;
}

std::vector<jpeg_scan_info> low_frequencies_first_script(int channels) {
  // Luma in three bands of the zigzag order, each starting a bit plane coarser than the one before (as a
  // JPEG quantisation table coarsens towards high frequencies), every band refined a plane at a time.
  const jpeg_scan_info low = scan({0}, 1, 5, 0, 1), mid = scan({0}, 6, 20, 0, 2), high = scan({0}, 21, 63, 0, 3);
  const jpeg_scan_info low_0 = scan({0}, 1, 5, 1, 0), mid_1 = scan({0}, 6, 20, 2, 1), mid_0 = scan({0}, 6, 20, 1, 0);
  const jpeg_scan_info high_2 = scan({0}, 21, 63, 3, 2), high_1 = scan({0}, 21, 63, 2, 1), high_0 = scan({0}, 21, 63, 1, 0);
  if (channels == 1) return {scan({0}, 0, 0, 0, 0), low, mid, high, low_0, mid_1, high_2, mid_0, high_1, high_0};
  return {scan({0, 1, 2}, 0, 0, 0, 0), low, scan({1}, 1, 63, 0, 1), scan({2}, 1, 63, 0, 1), mid, high, low_0, mid_1, high_2,
          scan({1}, 1, 63, 1, 0), scan({2}, 1, 63, 1, 0), mid_0, high_1, high_0};
}

std::vector<jpeg_scan_info> libjpeg_simple_script(int channels) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  c.input_components = channels;
  c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_simple_progression(&c);  // into memory libjpeg owns until the struct is destroyed
  std::vector<jpeg_scan_info> script(c.scan_info, c.scan_info + c.num_scans);
  jpeg_destroy_compress(&c);
  return script;
}

std::vector<jpeg_scan_info> bit_plane_script(int channels, int top) {
  std::vector<jpeg_scan_info> s;
  jpeg_scan_info dc{};
  dc.comps_in_scan = channels;
  for (int c = 0; c < channels; ++c) dc.component_index[c] = c;
  s.push_back(dc);  // Ss = Se = Ah = Al = 0
  auto ac = [&](int comp, int ah, int al) {
    jpeg_scan_info i{};
    i.comps_in_scan = 1;
    i.component_index[0] = comp;
    i.Ss = 1;
    i.Se = 63;
    i.Ah = ah;
    i.Al = al;
    s.push_back(i);
  };
  const int chroma_top = std::max(0, top - 1);
  for (int al = top; al >= 0; --al) {
    ac(0, al == top ? 0 : al + 1, al);
    if (channels == 3 && al <= chroma_top)
      for (int comp : {1, 2}) ac(comp, al == chroma_top ? 0 : al + 1, al);
  }
  return s;
}

}  // namespace texmesh
