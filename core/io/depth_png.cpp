#include "core/io/depth_png.h"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"

namespace opensf {
namespace {

constexpr std::array<std::uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kHeaderBytes = 8 + 8 + 13;  // signature, chunk length+type, IHDR data

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::vector<std::uint8_t> readBytes(const std::filesystem::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw Error(file.string() + " does not exist");
    throw Error("cannot read " + file.string() + ": " + std::strerror(errno));
  }
  std::vector<std::uint8_t> bytes;
  if (limit == 0) {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } else {
    bytes.resize(limit);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(limit));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  }
  return bytes;
}

void writeBytesAtomically(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::filesystem::path temp = file;
  temp += ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (out) out.write(reinterpret_cast<const char*>(bytes.data()),
                       static_cast<std::streamsize>(bytes.size()));
    if (out) out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw Error("cannot write " + file.string() + ": " + why);
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, file, ec);
  if (ec) throw Error("cannot write " + file.string() + ": " + ec.message());
}

}  // namespace

PngHeader parsePngHeader(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < kSignature.size() ||
      !std::equal(kSignature.begin(), kSignature.end(), bytes.begin()))
    throw Error(name + " is not a PNG file");
  if (bytes.size() < kHeaderBytes) throw Error(name + " is a truncated PNG (no header)");
  if (std::memcmp(bytes.data() + 12, "IHDR", 4) != 0)
    throw Error(name + " is a corrupt PNG (first chunk is not IHDR)");
  PngHeader h;
  const std::uint32_t w = bigEndian32(bytes.data() + 16);
  const std::uint32_t hgt = bigEndian32(bytes.data() + 20);
  if (w == 0 || hgt == 0 || w > 16384 || hgt > 16384)
    throw Error(name + " is a corrupt PNG (size " + std::to_string(w) + "x" + std::to_string(hgt) + ")");
  h.width = static_cast<int>(w);
  h.height = static_cast<int>(hgt);
  h.bit_depth = bytes[24];
  h.color_type = bytes[25];
  return h;
}

PngHeader readPngHeader(const std::filesystem::path& file) {
  return parsePngHeader(readBytes(file, kHeaderBytes), file.string());
}

void checkDepthPngHeader(const PngHeader& h, const std::string& name) {
  const bool gray = h.color_type == 0;
  if (!gray && h.color_type != 4)
    throw Error(name + " is a colour PNG; a depth frame is a 16-bit grayscale PNG in mm");
  if (h.color_type == 4)
    throw Error(name + " has an alpha channel; a depth frame is a 16-bit grayscale PNG in mm");
  if (h.bit_depth != 16)
    throw Error(name + " is a " + std::to_string(h.bit_depth) +
                "-bit PNG; a depth frame is a 16-bit grayscale PNG in mm");
}

cv::Mat1w decodeDepthPng(std::span<const std::uint8_t> bytes, const std::string& name) {
  checkDepthPngHeader(parsePngHeader(bytes, name), name);
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw Error(name + " is a corrupt PNG (its image data cannot be decoded)");
  if (image.type() != CV_16UC1)
    throw Error(name + " decodes to an unexpected pixel format; expected 16-bit grayscale");
  return image;
}

cv::Mat1w readDepthPng(const std::filesystem::path& file) {
  const auto bytes = readBytes(file, 0);
  return decodeDepthPng(bytes, file.string());
}

void writeImagePng(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  // Level 1: recording must keep up with the camera; the size gain above 1 is small for depth.
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    throw Error("cannot encode " + file.string() + " as PNG");
  writeBytesAtomically(file, bytes);
}

void writeDepthPng(const std::filesystem::path& file, const cv::Mat1w& depth_mm) {
  writeImagePng(file, depth_mm);
}

}  // namespace opensf
