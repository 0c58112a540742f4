// povcodec: converter and analyser for POV-Ray's saved photon maps. Parses the command line
// and hands over to one subcommand; all work is in the subcommand files and the core library.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ext/stdio_sync_filebuf.h>
#include <iostream>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "help.h"
#include "povcodec/io/output_file.h"

namespace {

// The errno of the first failed write to standard output: stdio keeps only a flag, and by the
// time the command ends errno says something else.
int gStdoutErrno = 0;

ssize_t writeStdout(void*, const char* data, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(STDOUT_FILENO, data + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      if (!gStdoutErrno) gStdoutErrno = k < 0 ? errno : ENOSPC;
      return done ? static_cast<ssize_t>(done) : -1;
    }
    done += static_cast<size_t>(k);
  }
  return static_cast<ssize_t>(n);
}

// stdout and std::cout (libstdc++'s stdio_sync_filebuf, as sync_with_stdio gives it) through
// one stdio stream whose writes record why they failed; buffered as glibc buffers stdout.
void recordStdoutErrors() {
  static __gnu_cxx::stdio_sync_filebuf<char>* buf = nullptr;
  FILE* f =
      ::fopencookie(nullptr, "w", cookie_io_functions_t{nullptr, writeStdout, nullptr, nullptr});
  if (!f) return;  // keep the plain stdout; errors are still seen, without their cause
  std::fflush(stdout);
  std::setvbuf(f, nullptr, ::isatty(STDOUT_FILENO) ? _IOLBF : _IOFBF, BUFSIZ);
  stdout = f;
  buf = new __gnu_cxx::stdio_sync_filebuf<char>(f);
  std::cout.rdbuf(buf);
}

// Every command's data goes to standard output; a regression script gates on the exit code, so
// output that did not arrive (a full disk, /dev/full, an I/O error) must not exit 0. Flushes
// and closes stdout and turns any error into exit 3 with one line. A reader that went away
// (EPIPE, with SIGPIPE ignored; otherwise SIGPIPE ends the process first) is not an error of
// ours: `povcodec info m.ph | head -1` keeps its code.
int checkStandardOutput(int code) {
  std::cout.flush();
  bool failed = std::cout.bad();
  failed |= std::fflush(stdout) != 0;
  failed |= std::ferror(stdout) != 0;
  int why = gStdoutErrno;
  if (::close(STDOUT_FILENO) != 0 && errno != EBADF) {
    failed = true;
    why = errno;
  }
  if (!failed || why == EPIPE) return code;
  std::cerr << "povcodec: (standard output): cannot write"
            << (why ? std::string(": ") + std::strerror(why) : std::string())
            << "; the output is incomplete\n";
  return povcodec::cli::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace povcodec::cli;
  CLI::App app{
      "Convert and analyse POV-Ray photon maps (legacy, FS264, tuned16 and oct24 "
      "directions).",
      "povcodec"};
  // Before the commands are added: each takes its parent's formatter.
  app.formatter(std::make_shared<HelpFormatter>(helpWidth()));
  app.set_help_flag("-h,--help", "Print this help and exit");
  app.set_version_flag("-V,--version", std::string("povcodec ") + POVCODEC_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  // Before any thread starts: temporary output files are removed on SIGINT, SIGTERM, ...
  povcodec::installOutputCleanup();
  recordStdoutErrors();

  // Only the named command registers its options: registering all seven is a sizeable share of
  // the work of `info` or `convert` on a small map, which a script converting or checking many
  // maps pays at each start. Without a command word (`--help`, `--version`, nothing), all of
  // them, for the listing.
  struct Entry {
    const char* name;
    Command (*setup)(CLI::App&);
  };
  static constexpr Entry kCommands[] = {
      {"convert", setupConvert}, {"info", setupInfo},   {"compare", setupCompare},
      {"scheme", setupScheme},   {"stats", setupStats}, {"bench", setupBench},
      {"render", setupRender},
  };
  std::vector<Command> commands;
  auto add = [&](const Entry& e) {
    commands.push_back(e.setup(app));
    if (commands.back().app->get_name() != e.name)  // the table and the setups must agree
      throw std::logic_error(std::string("command table names '") + e.name + "', setup '" +
                             commands.back().app->get_name() + "'");
  };
  // `povcodec help CMD` is `povcodec CMD --help` (as git's); `povcodec help` the listing.
  std::vector<char*> args(argv, argv + argc);
  static char helpFlag[] = "--help";
  if (args.size() > 1 && std::strcmp(args[1], "help") == 0) {
    args.erase(args.begin() + 1);
    if (args.size() > 2) args.resize(2);
    args.push_back(helpFlag);
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  if (argc > 1 && argv[1][0] != '-') {
    const Entry* named = nullptr;
    for (const Entry& e : kCommands)
      if (std::strcmp(e.name, argv[1]) == 0) named = &e;
    // CLI11 would only say that a subcommand is required; name the word it did not know.
    if (!named) {
      std::cerr << "povcodec: " << unknownCommandMessage(argv[1]) << "\n";
      return kUsage;
    }
    add(*named);
  } else {
    for (const Entry& e : kCommands) add(e);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return checkStandardOutput(app.exit(e));  // --help or --version: on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    // One line on stderr naming the mistake, then the exit code every command uses for usage
    // errors.
    std::cerr << "povcodec: " << usageMessage(app, e) << "\n";
    return kUsage;
  }
  for (const auto& c : commands) {
    if (!c.app->parsed()) continue;
    int code = kBadInput;
    try {
      code = c.run(std::cout, std::cerr);
    } catch (const std::bad_alloc&) {
      std::cerr << "povcodec: out of memory\n";
    } catch (const std::exception& e) {  // destructors have removed every temporary file
      std::cerr << "povcodec: internal error: " << e.what() << "\n";
    }
    return checkStandardOutput(code);
  }
  return kUsage;
}
