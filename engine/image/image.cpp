#include "image/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO_FOPEN_FAILURE_STRINGS
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "core/error.h"

namespace strata {

void writePng(const std::string& path, const ImageRGBA8& image) {
  if (image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4 || image.width == 0)
    throw Error("writePng: image size does not match its pixels");
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (!stbi_write_png(path.c_str(), static_cast<int>(image.width), static_cast<int>(image.height), 4,
                      image.pixels.data(), static_cast<int>(image.width * 4)))
    throw InputError(path, "cannot write PNG");
}

ImageRGBA8 readPng(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data)
    throw InputError(path,
                     std::string("cannot read PNG: ") + (stbi_failure_reason() ? stbi_failure_reason() : "unknown"));
  ImageRGBA8 img;
  img.width = static_cast<uint32_t>(w);
  img.height = static_cast<uint32_t>(h);
  img.pixels.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

std::string ImageCompareResult::summary() const {
  std::ostringstream o;
  if (!sameSize) return "images differ in size";
  o << differentPixels << " of " << totalPixels << " pixels differ (max channel difference " << maxChannelDifference
    << ", RMSE " << rmse << ", PSNR " << (std::isinf(psnr) ? std::string("inf") : std::to_string(psnr)) << " dB)";
  return o.str();
}

ImageCompareResult compareImages(const ImageRGBA8& a, const ImageRGBA8& e, const ImageCompareOptions& opt) {
  ImageCompareResult r;
  r.sameSize = a.width == e.width && a.height == e.height && a.pixels.size() == e.pixels.size();
  if (!r.sameSize) return r;
  r.totalPixels = static_cast<size_t>(a.width) * a.height;
  double sq = 0.0;
  for (size_t p = 0; p < r.totalPixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(static_cast<int>(a.pixels[p * 4 + c]) - static_cast<int>(e.pixels[p * 4 + c]));
      worst = std::max(worst, d);
      sq += static_cast<double>(d) * d;
    }
    r.maxChannelDifference = std::max(r.maxChannelDifference, worst);
    if (worst > opt.channelTolerance) ++r.differentPixels;
  }
  r.rmse = std::sqrt(sq / (static_cast<double>(r.totalPixels) * 4.0));
  r.psnr = r.rmse == 0.0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(255.0 / r.rmse);
  r.passed =
      static_cast<double>(r.differentPixels) <= opt.allowedDifferentFraction * static_cast<double>(r.totalPixels);
  return r;
}

ImageRGBA8 diffImage(const ImageRGBA8& a, const ImageRGBA8& e) {
  ImageRGBA8 d;
  d.width = std::min(a.width, e.width);
  d.height = std::min(a.height, e.height);
  d.pixels.assign(static_cast<size_t>(d.width) * d.height * 4, 0);
  for (uint32_t y = 0; y < d.height; ++y)
    for (uint32_t x = 0; x < d.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(a.at(x, y)[c] - e.at(x, y)[c]));
      uint8_t* p = d.at(x, y);
      p[0] = static_cast<uint8_t>(worst == 0 ? 0 : std::min(255, 64 + worst * 4));
      p[3] = 255;
    }
  return d;
}

ImageCompareResult compareWithGolden(const ImageRGBA8& actual, const std::string& goldenPath,
                                     const std::string& outPrefix, const ImageCompareOptions& opt) {
  const ImageRGBA8 expected = readPng(goldenPath);
  ImageCompareResult r = compareImages(actual, expected, opt);
  if (!r.passed) {
    writePng(outPrefix + ".actual.png", actual);
    writePng(outPrefix + ".expected.png", expected);
    if (r.sameSize) writePng(outPrefix + ".diff.png", diffImage(actual, expected));
  }
  return r;
}

}  // namespace strata
