#include "core/sources/source.h"

#include "core/util/error.h"

namespace opensf {

void RecordedSource::checkFrameIndex(std::int64_t index) const {
  if (index < 0 || index >= frameCount())
    throw Error("cannot seek to frame " + std::to_string(index) + ": " + info().name + " has frames 0 to " +
                std::to_string(frameCount() - 1));
}

}  // namespace opensf
