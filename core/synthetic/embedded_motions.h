#pragma once
// The motion clips of assets/motions/, compiled into the binary by CMake
// (core/synthetic/embed_files.cmake writes the definitions), so the product
// runs from anywhere without its source tree.
#include <cstddef>

namespace opensf {

struct EmbeddedFile {
  const char* name;  // file name, e.g. "wave_right.json"
  const char* text;  // its bytes, NUL-terminated
};

extern const EmbeddedFile kEmbeddedMotions[];
extern const std::size_t kEmbeddedMotionCount;

}  // namespace opensf
