// opensf: the headless tracker. Every subcommand prints one line to stderr
// and exits non-zero on any error.
#include <iostream>

#include "cli/cli_common.h"
#include "core/util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"OpenSF: skeleton tracking from depth cameras (headless)", "opensf"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "opensf 0.1.0");
  opensf::cli::addCommandParams(app);
  opensf::cli::addCommandInfo(app);
  opensf::cli::addCommandConvert(app);
  opensf::cli::addCommandTrack(app);
  opensf::cli::addCommandRecord(app);
  opensf::cli::addCommandDevices(app);
  opensf::cli::addCommandFeatures(app);
  opensf::cli::addCommandSegment(app);
  opensf::cli::addCommandEval(app);
  opensf::cli::addCommandBench(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "opensf: " << e.what() << " (opensf --help)\n";
    return 2;
  } catch (const opensf::Error& e) {
    std::cerr << "opensf: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "opensf: unexpected error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
