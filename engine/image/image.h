// RGBA8 images on the CPU: PNG write and read (stb), and the comparison the image-diff tests
// use (per-channel tolerance, allowed fraction of differing pixels, and on failure the
// actual, expected and a diff image written side by side).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace strata {

struct ImageRGBA8 {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> pixels;  // row-major, 4 bytes a pixel, top row first

  const uint8_t* at(uint32_t x, uint32_t y) const { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
  uint8_t* at(uint32_t x, uint32_t y) { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
};

void writePng(const std::string& path, const ImageRGBA8& image);
/// Throws InputError(path, ...) if the file is missing or not a readable image.
ImageRGBA8 readPng(const std::string& path);

struct ImageCompareOptions {
  int channelTolerance = 2;  // |a - b| <= this per channel counts as equal
  double allowedDifferentFraction = 0.0;
};

struct ImageCompareResult {
  bool sameSize = false;
  size_t differentPixels = 0;
  size_t totalPixels = 0;
  int maxChannelDifference = 0;
  double rmse = 0.0;  // over all channels, in 0..255 units
  double psnr = 0.0;  // dB; infinity when identical
  bool passed = false;
  std::string summary() const;
};

ImageCompareResult compareImages(const ImageRGBA8& actual, const ImageRGBA8& expected, const ImageCompareOptions& opt);

/// A visual diff: black where equal, red scaled by the largest channel difference elsewhere.
ImageRGBA8 diffImage(const ImageRGBA8& actual, const ImageRGBA8& expected);

/// Compares against a golden PNG. On failure writes <outPrefix>.actual.png,
/// <outPrefix>.expected.png and <outPrefix>.diff.png and says so in the summary.
ImageCompareResult compareWithGolden(const ImageRGBA8& actual, const std::string& goldenPath,
                                     const std::string& outPrefix, const ImageCompareOptions& opt);

}  // namespace strata
