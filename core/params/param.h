#pragma once
// A tunable parameter: its description (ParamSpec) and a typed reference to
// the field that stores it (ParamRef). Each stage's Params struct lists its
// fields through visit(); the registry, --set, presets, the sliders and the
// docs table are all built from those lists, so a field exists once.
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace opensf {

// A width x height pair (the manual's IsoPatchResizing).
struct Size2 {
  int width = 0;
  int height = 0;
  bool operator==(const Size2&) const = default;
};

enum class ParamType { Float, Int, Bool, Enum, Size };

struct ParamSpec {
  std::string key;    // "segmentation.threshold": group '.' name
  std::string label;  // "Threshold"
  std::string unit;   // "m", "px", "frames", "" for none
  std::string doc;    // one line, the manual's meaning
  double min = 0;     // for Float/Int/Size (per component)
  double max = 0;
  double step = 0;    // slider step; 0 = let the UI choose
  bool log_scale = false;          // slider on a logarithmic scale (noise terms)
  std::vector<std::string> choices;  // Enum: the names; Int: allowed values ("4","8"); empty = any in range
  std::string manual;  // the 2012 setter name ("setThreshold"), empty when new
  bool implemented = true;  // false until the stage that owns it uses it

  // Filled by the registry from the default-constructed owner:
  ParamType type = ParamType::Float;
  std::string group;  // key up to the last '.'
};

using ParamRef = std::variant<double*, int*, bool*, std::string*, Size2*>;
using ParamVisitor = std::function<void(const ParamSpec&, ParamRef)>;

}  // namespace opensf
