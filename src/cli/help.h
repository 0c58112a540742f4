// The text a user reads: `--help` of povcodec and of each command, and the one-line usage
// errors. CLI11 parses; this formats, so that no CLI11 wording (`ENUM:value in {...} OR {...}`,
// "files is required") reaches a user, and `--help` keeps the shape help2man reads (a `Usage:`
// line, sections ending in ':', options with their leading dashes).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace povcodec::cli {

// What --help says of a command beyond its options: a one-line summary (the command list),
// the synopsis, the names the synopsis gives its operands, and examples a user can run.
struct CommandHelp {
  const char* name;
  const char* summary;
  std::vector<const char*> synopsis;  // after "povcodec NAME "
  // CLI11's name of each positional (as the setup registers it) and the synopsis's name of it.
  std::vector<std::pair<const char*, const char*>> operands;
  std::vector<std::pair<const char*, const char*>> examples;  // command, what it does
};

const std::vector<CommandHelp>& commandHelp();
const CommandHelp* findCommandHelp(const std::string& name);

// Columns the help is wrapped to: the terminal's (at most 100, for the eye) when standard
// output is one, otherwise 80, so a pipe, a file or help2man sees the same text.
std::size_t helpWidth();

// `text` wrapped to `width` columns: the first line starts at column `first` (the caller has
// written that much), every further one is indented by `indent` spaces. Keeps explicit newlines.
std::string wrap(const std::string& text, std::size_t width, std::size_t indent,
                 std::size_t first = 0);

// The value an option takes as --help shows it: its words for a choice (`centre|edge`),
// otherwise the metavariable (FILE, DIR, N, NUMBER, TEXT).
std::string valueName(const CLI::Option& option);

// --help of povcodec (the command list, exit codes, examples) and of each command.
class HelpFormatter : public CLI::FormatterBase {
 public:
  explicit HelpFormatter(std::size_t width) : width_(width) {}
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override;

 private:
  std::string rootHelp(const CLI::App& app) const;
  std::string commandHelpText(const CLI::App& app) const;
  std::size_t width_;
};

// The one line (without "povcodec: " or newline) that replaces CLI11's message for a parse
// error of `root`'s command line: the unknown option or command by name with the closest valid
// one, a missing operand by the synopsis's name, a bad choice with the words it takes; then
// the pointer to the command's own --help.
std::string usageMessage(const CLI::App& root, const CLI::ParseError& error);

// The unknown-command line for `word` (not one of the commands).
std::string unknownCommandMessage(const std::string& word);

// The candidate closest to `word` (Damerau-Levenshtein distance, as git's "did you mean"), or
// empty when none is close: at most one edit per three characters, or `word` is a prefix of
// exactly one candidate.
std::string closestWord(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace povcodec::cli
