#include "core/util/file_util.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/util/error.h"

namespace opensf {

std::string readTextFile(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(what + " " + file.string() + " does not exist");
  if (std::filesystem::is_directory(file, ec))
    throw Error(what + " " + file.string() + " is a folder, expected a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(what + " " + file.string() + " cannot be read: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

void writeFileAtomically(const std::filesystem::path& file, const std::string& content) {
  std::filesystem::path temp = file;
  temp += ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (out) out << content;
    if (out) out.flush();
    if (!out) {
      // Name the file the caller asked for (the temporary is ours) and leave no half file behind.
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

}  // namespace opensf
