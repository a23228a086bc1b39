#pragma once
// Sources are named by one string: a recording folder, a .oni file,
// openni[:URI], freenect[:INDEX] or synthetic[:CLIP].
#include <memory>
#include <string>
#include <vector>

#include "core/pipeline/param_set.h"
#include "core/sources/source.h"

namespace opensf {

struct SourceKind {
  std::string syntax;       // "synthetic[:CLIP]"
  std::string description;  // one line
};

const std::vector<SourceKind>& sourceKinds();

// Opens the named source; throws Error with one clear message when the name
// is unknown or the file or device is missing.
// Device and synthetic sources take their settings from `params`.
std::unique_ptr<Source> openSource(const std::string& name, const ParamSet& params = {});

}  // namespace opensf
