// The CLI's --set key=value: each input line is one argument after
// `opensf <command>`, parsed by CLI11 with the real ParamOptions, then
// resolved into a ParamSet as every subcommand does. --preset is dropped
// (the preset loader has its own target and the fuzzer must not read files).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "core/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> args = {"opensf-fuzz"};
  std::size_t pos = 0;
  while (pos <= input.size() && args.size() < 64) {
    const auto end = input.find('\n', pos);
    args.push_back(input.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());

  CLI::App app{"fuzz"};
  opensf::cli::ParamOptions options;
  options.addTo(app);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
    return 0;  // a syntax error: the CLI prints it and exits 2
  }
  options.preset_file.clear();
  try {
    (void)options.resolve();
  } catch (const opensf::Error&) {
    // One clear message, exit 1.
  }
  return 0;
}
