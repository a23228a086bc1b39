#pragma once
#include <filesystem>
#include <string>

namespace opensf {

// The whole file as text; throws Error naming `what` and the path when it
// cannot be read.
std::string readTextFile(const std::filesystem::path& file, const std::string& what);
// Writes to a temporary beside `file`, then renames it into place, so a
// reader never sees half a file (and a kill leaves the old one).
void writeFileAtomically(const std::filesystem::path& file, const std::string& content);

}  // namespace opensf
