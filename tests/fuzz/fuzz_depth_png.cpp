// The PNG frame loader: header check and decode of a 16-bit depth PNG, as
// readDepthPng does with a file's bytes. A bad file may only throw
// opensf::Error; a good one decodes to the size its header says.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/io/depth_png.h"
#include "core/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  try {
    const opensf::PngHeader header = opensf::parsePngHeader(bytes, "fuzz.png");
    const cv::Mat1w depth = opensf::decodeDepthPng(bytes, "fuzz.png");
    if (depth.cols != header.width || depth.rows != header.height) std::abort();
  } catch (const opensf::Error&) {
  }
  return 0;
}
