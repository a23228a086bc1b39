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
  bool available;           // false until this build can open it
};

const std::vector<SourceKind>& sourceKinds();

// Opens the named source; throws Error with one clear message when the name
// is unknown, the file or device is missing, or the kind is not built yet.
// Sources with parameters of their own (the synthetic scene) take them from
// `params`; the one-argument form uses the defaults.
std::unique_ptr<Source> openSource(const std::string& name, const ParamSet& params);
std::unique_ptr<Source> openSource(const std::string& name);

}  // namespace opensf
