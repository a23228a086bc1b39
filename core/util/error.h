#pragma once
// One error type for everything a user can cause (bad file, bad value, no
// device). Its message names the thing and says what was expected; the CLI
// prints it as one line, the workbench shows it in the window.
#include <stdexcept>
#include <string>

namespace opensf {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace opensf
