// povcodec: converter and analyser for POV-Ray's saved photon maps. Parses the command line
// and hands over to one subcommand; all work is in the subcommand files and the core library.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <vector>

#include "commands.h"
#include "povcodec/io/output_file.h"

namespace {

// Every command's data goes to standard output; a regression script gates on the exit code, so
// output that did not arrive (a full disk, /dev/full, an I/O error) must not exit 0. Flushes
// and closes stdout and turns any error into exit 3 with one line. A reader that went away
// (EPIPE, with SIGPIPE ignored; otherwise SIGPIPE ends the process first) is not an error of
// ours: `povcodec info m.ph | head -1` keeps its code.
int checkStandardOutput(int code) {
  errno = 0;  // cout's flush is stdio's (sync_with_stdio): a failing write sets it here
  std::cout.flush();
  bool failed = std::cout.bad();
  failed |= std::fflush(stdout) != 0;
  failed |= std::ferror(stdout) != 0;
  int why = errno;
  if (::close(STDOUT_FILENO) != 0 && errno != EBADF) {
    failed = true;
    why = errno;
  }
  if (!failed || why == EPIPE) return code;
  // stdio keeps no record of why an earlier write failed; errno is trusted only when it is one
  // a write sets, else the line says just what is known.
  const bool writeErrno = why == ENOSPC || why == EIO || why == EFBIG || why == EDQUOT ||
                          why == EBADF || why == ENXIO || why == EINVAL || why == EAGAIN;
  std::cerr << "povcodec: (standard output): cannot write"
            << (writeErrno ? std::string(": ") + std::strerror(why) : std::string())
            << "; the output is incomplete\n";
  return povcodec::cli::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace povcodec::cli;
  CLI::App app{"povcodec: convert and analyse POV-Ray photon maps (legacy and FS264 directions)",
               "povcodec"};
  app.set_version_flag("--version", std::string("povcodec ") + POVCODEC_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  // Before any thread starts: temporary output files are removed on SIGINT, SIGTERM, ...
  povcodec::installOutputCleanup();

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
    return checkStandardOutput(app.exit(e));  // --help or --version: on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    // One line on stderr, then the exit code every subcommand uses for usage errors.
    std::cerr << "povcodec: " << e.what() << " (see povcodec --help)\n";
    return kUsage;
  }
  for (const auto& c : commands) {
    if (!c.app->parsed()) continue;
    int code = kBadInput;
    try {
      code = c.run();
    } catch (const std::bad_alloc&) {
      std::cerr << "povcodec: out of memory\n";
    } catch (const std::exception& e) {  // destructors have removed every temporary file
      std::cerr << "povcodec: internal error: " << e.what() << "\n";
    }
    return checkStandardOutput(code);
  }
  return kUsage;
}
