#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "core/params/param_docs.h"

namespace opensf::cli {

void addCommandParams(CLI::App& app) {
  auto* cmd = app.add_subcommand("params", "Print every parameter with its default, unit and range");
  auto format = std::make_shared<std::string>("text");
  cmd->add_option("--format", *format, "text, md or json")->check(CLI::IsMember({"text", "md", "json"}));
  cmd->callback([format] {
    if (*format == "md") std::cout << parameterTableMarkdown();
    else if (*format == "json") std::cout << parameterTableJson().dump(2) << "\n";
    else std::cout << parameterTableText();
  });
}

}  // namespace opensf::cli
