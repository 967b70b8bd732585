// Progressive JPEG tiles that share one set of Huffman tables per scan (issue 11, point 3; docs/streaming.md).
// libjpeg-turbo always writes a progressive image with tables optimised per scan, and a tile encoded on
// its own carries them all (a few hundred bytes a tile). Here equal-sized tiles are stacked into one
// strip image, one tile wide, and encoded once with a restart interval of one tile's MCUs: every tile's
// part of every scan is then a run of whole restart intervals, coded with the strip's (texture-wide)
// tables, its DC predictions and end-of-band runs starting afresh. Cut out and put after the strip's
// frame header (its height set to one tile's) and each scan's markers, that part is a standard
// progressive JPEG of the tile, and any prefix of its scans, ended with EOI, is one too.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <cstdio>
// jpeglib.h needs FILE and size_t first.
#include <jpeglib.h>

namespace texmesh {

struct ProgressiveStrip {
  int tileHeight = 0;
  std::vector<std::uint8_t> frame;                   // SOI through SOF2, the height one tile's
  std::vector<std::vector<std::uint8_t>> scanMarkers;  // [scan] the markers before its data (DHT, DRI, SOS)
  std::vector<std::vector<std::vector<std::uint8_t>>> data;  // [tile][scan] its entropy-coded bytes, RSTs renumbered
  std::size_t sharedBytes() const;                   // frame and every scan's markers: sent once per strip
};

using QuantTable = std::array<unsigned, 64>;  // natural (row-major) order

// The quantisation tables of a JPEG file, by slot.
std::vector<QuantTable> jpeg_quant_tables(const std::vector<std::uint8_t>& jpeg);

struct StripCoding {
  int quality = 100;               // IJG quality of the tables, unless `tables` are given
  std::vector<QuantTable> tables;  // slot 0 luma, 1 chroma (a source JPEG's own: its cliff kept)
  std::vector<jpeg_scan_info> script;  // empty: low_frequencies_first_script
  bool fullChroma = false;         // 4:4:4 instead of 4:2:0
};

// The tiles (each `width` x `height`, rows `pitch` bytes apart) as one strip; at most 65535 / height
// tiles (JPEG's largest height), each whole MCUs (16 texels, 8 in 4:4:4 or grey) unless it is alone.
ProgressiveStrip encode_progressive_strip(const std::vector<const std::uint8_t*>& tiles, int width, int height, int pitch, int channels, const StripCoding& coding);

// Tile `tile`'s first `scans` scans as a JPEG file any decoder reads.
std::vector<std::uint8_t> progressive_prefix(const ProgressiveStrip& strip, std::size_t tile, std::size_t scans);

// The scan script a coding uses for `channels` (1 or 3) components.
std::vector<jpeg_scan_info> strip_script(const StripCoding& coding, int channels);

// The stream's scan script, so that every prefix serves every viewing distance: the DC exact in the first
// scan; then the luma's lowest frequencies (zigzag 1 to 5) at half precision, the next (6 to 20) at a
// quarter, the rest at an eighth, the chroma at half; then refinements a bit plane at a time, lower bands
// first. Each prefix is then quantised like a JPEG table (coarser towards high frequencies) rather than
// flat, and a view several texels to a pixel, which sees the low frequencies only, gets them early;
// libjpeg's simple progression holds the DC at half precision until its seventh scan and spends early
// bytes alike on frequencies such a view filters away (docs/streaming.md, "The scan script").
std::vector<jpeg_scan_info> low_frequencies_first_script(int channels);

// libjpeg's jpeg_simple_progression script, for comparison.
std::vector<jpeg_scan_info> libjpeg_simple_script(int channels);

// A scan script of successive approximation alone: DC in full, then each component's AC coefficients a
// bit plane at a time from bit `top` down, luma first at each plane (the chroma planes a step behind).
std::vector<jpeg_scan_info> bit_plane_script(int channels, int top);

}  // namespace texmesh
