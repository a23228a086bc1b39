#pragma once
// 16-bit depth PNGs (mm, one channel): the project's frame file format.
// Every failure names the file and says what was expected.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace opensf {

struct PngHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int color_type = 0;  // 0 gray, 2 RGB, 3 palette, 4 gray+alpha, 6 RGBA
};

// Reads only the signature and IHDR chunk (cheap: used to check whole
// recordings when they are opened).
PngHeader readPngHeader(const std::filesystem::path& file);
PngHeader parsePngHeader(std::span<const std::uint8_t> bytes, const std::string& name);
// Throws Error unless the header is a 16-bit single-channel image.
void checkDepthPngHeader(const PngHeader& header, const std::string& name);

// Decodes a 16-bit grayscale PNG; `name` is used in error messages.
cv::Mat1w decodeDepthPng(std::span<const std::uint8_t> bytes, const std::string& name);
cv::Mat1w readDepthPng(const std::filesystem::path& file);
// Writes atomically (temporary + rename): a reader never sees half a file.
void writeDepthPng(const std::filesystem::path& file, const cv::Mat1w& depth_mm);
void writeImagePng(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace opensf
