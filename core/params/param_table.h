#pragma once
// ParamTable: every parameter of a params root (anything with
// visit(ParamVisitor)), addressable by key, with checked get/set. Built over
// a default-constructed root it is the registry: the defaults are the field
// initialisers of each stage's Params struct, nothing else.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/params/param.h"

namespace opensf {

using ParamValue = std::variant<double, int, bool, std::string, Size2>;

struct ParamEntry {
  ParamSpec spec;
  ParamRef ref;
};

class ParamTable {
 public:
  template <class Root>
  explicit ParamTable(Root& root) {
    root.visit([this](const ParamSpec& spec, ParamRef ref) { add(spec, ref); });
  }

  const std::vector<ParamEntry>& entries() const { return entries_; }
  const ParamEntry* find(std::string_view key) const;
  const ParamEntry& at(std::string_view key) const;  // throws Error naming an unknown key

  ParamValue get(std::string_view key) const;
  // Checks type, range and allowed values; throws Error naming the key.
  void set(std::string_view key, const ParamValue& value);
  // "key=value" as on the command line (--set).
  void setFromText(std::string_view assignment);

 private:
  void add(ParamSpec spec, ParamRef ref);
  std::vector<ParamEntry> entries_;
};

ParamValue readRef(ParamRef ref);
// The value for `spec`, parsed from text ("0.2", "true", "160x120", "first").
ParamValue parseParamValue(const ParamSpec& spec, std::string_view text);
// Throws Error when `value` does not fit `spec` (type, range, choices).
void checkParamValue(const ParamSpec& spec, const ParamValue& value);
std::string formatParamValue(const ParamValue& value);
std::string_view paramTypeName(ParamType type);

}  // namespace opensf
