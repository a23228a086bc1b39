#pragma once
// The parameter table for people (`opensf params`, docs/parameters.md) and
// machines (--format json), generated from the registry.
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace opensf {

std::string parameterTableText();
std::string parameterTableMarkdown();
nlohmann::json parameterTableJson();

}  // namespace opensf
