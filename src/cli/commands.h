// Each subcommand lives in its own cmd_NAME.cpp: an options struct, a setupNAME() that registers
// it with CLI11, and a run function that writes to the streams it is given (so tests can check
// the exact output). main.cpp lists them.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace povcodec::cli {

// Exit codes, the same for every subcommand (README, "Exit codes").
enum Exit : int {
  kOk = 0,
  kCheckFailed = 1,  // a comparison or threshold did not hold
  kUsage = 2,        // bad arguments
  kBadInput = 3,     // unreadable, malformed or unwritable file
};

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command setupConvert(CLI::App& root);
Command setupInfo(CLI::App& root);
Command setupCompare(CLI::App& root);
Command setupScheme(CLI::App& root);
Command setupStats(CLI::App& root);
Command setupBench(CLI::App& root);
Command setupRender(CLI::App& root);

}  // namespace povcodec::cli
