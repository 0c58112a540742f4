// povcodec: converter and analyser for POV-Ray's saved photon maps. Parses the command line
// and hands over to one subcommand; all work is in the subcommand files and the core library.
#include <iostream>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace povcodec::cli;
  CLI::App app{"povcodec: convert and analyse POV-Ray photon maps (legacy and FS264 directions)",
               "povcodec"};
  app.set_version_flag("--version", std::string("povcodec ") + POVCODEC_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  const std::vector<Command> commands = {
      setupConvert(app), setupInfo(app),  setupCompare(app), setupScheme(app),
      setupStats(app),   setupBench(app), setupRender(app),
  };

  // CLI11 would only say that a subcommand is required; name the word it did not know.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const auto& c : commands) known |= c.app->get_name() == argv[1];
    if (!known) {
      std::cerr << "povcodec: unknown command '" << argv[1] << "' (see povcodec --help)\n";
      return kUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help or --version: printed on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    // One line on stderr, then the exit code every subcommand uses for usage errors.
    std::cerr << "povcodec: " << e.what() << " (see povcodec --help)\n";
    return kUsage;
  }
  for (const auto& c : commands)
    if (c.app->parsed()) return c.run();
  return kUsage;
}
