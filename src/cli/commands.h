// Each subcommand lives in its own cmd_NAME.cpp: an options struct, a setupNAME() that registers
// its options with CLI11 (the one place they are named), and a run(const Options&, out, err)
// that writes to the streams it is given (so tests can check the exact output). main.cpp lists
// them and passes std::cout and std::cerr.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <ostream>

namespace povcodec::cli {

// Exit codes, the same for every subcommand (README, "Exit codes").
enum Exit : int {
  kOk = 0,
  kCheckFailed = 1,  // a comparison or threshold did not hold
  kUsage = 2,        // bad arguments
  kBadInput = 3,     // unreadable, malformed or unwritable file
};

// What setupNAME() returns: the subcommand, and its run over the options CLI11 fills in when
// it parses the command line. The data goes to out, messages (one line each) to err.
struct Command {
  CLI::App* app;
  std::function<int(std::ostream& out, std::ostream& err)> run;
};

Command setupConvert(CLI::App& root);
Command setupInfo(CLI::App& root);
Command setupCompare(CLI::App& root);
Command setupScheme(CLI::App& root);
Command setupStats(CLI::App& root);
Command setupBench(CLI::App& root);
Command setupRender(CLI::App& root);

}  // namespace povcodec::cli
