#include "help.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace povcodec::cli {

const std::vector<CommandHelp>& commandHelp() {
  static const std::vector<CommandHelp> kHelp = {
      {"convert",
       "Re-encode a map's photon directions in another scheme",
       {"[OPTIONS] --to SCHEME IN OUT", "[OPTIONS] --to SCHEME -o DIR IN..."},
       {{"files", "IN OUT"}},
       {{"povcodec convert scene.ph scene.fs264.ph --to fs264",
         "write scene.ph with FS264 directions"},
        {"povcodec convert scene.fs264.ph scene.ph --to legacy",
         "back to POV-Ray's own bytes (no trailer)"},
        {"povcodec convert --to fs264 -o converted/ maps/*.ph",
         "a batch: each map to converted/NAME.ph"}}},
      {"info",
       "Describe maps: scheme, counts, size, bounds, kd-tree",
       {"[OPTIONS] MAP..."},
       {{"maps", "MAP"}},
       {{"povcodec info scene.ph", "what the map holds and how its directions are coded"},
        {"povcodec info --format json maps/*.ph", "one JSON object per map, failed ones too"}}},
      {"compare",
       "Compare two maps of the same photons (a map and its conversion)",
       {"[OPTIONS] A B"},
       {{"a", "A"}, {"b", "B"}},
       {{"povcodec compare scene.ph scene.fs264.ph",
         "exit 0 when the conversion kept the photons within the schemes' tolerance"},
        {"povcodec compare scene.ph copy.ph --max-angle 0", "exit 0 only for equal directions"},
        {"povcodec compare scene.ph scene.fs264.ph --format json", "the figures for a script"}}},
      {"scheme",
       "Print a direction scheme's rows and exact worst-case errors",
       {"[OPTIONS] SCHEME"},
       {{"scheme", "SCHEME"}},
       {{"povcodec scheme fs264", "FS264's rows, worst-case and mean error"},
        {"povcodec scheme legacy --format csv", "legacy's rows as CSV"}}},
      {"stats",
       "Angular error and code use of a map's directions by latitude",
       {"[OPTIONS] MAP"},
       {{"map", "MAP"}},
       {{"povcodec stats scene.ph", "what converting to FS264 or legacy would cost"},
        {"povcodec stats scene.ph --truth scenes/mirror.truth.json",
         "errors against the scene's exact directions"},
        {"povcodec stats scene.ph --format csv", "one CSV row per latitude band"}}},
      {"bench",
       "Every direction codec side by side: error and speed",
       {"[OPTIONS]"},
       {},
       {{"povcodec bench", "error and encode/decode speed of every codec"},
        {"povcodec bench --list", "the codec names --codecs takes"},
        {"povcodec bench --stability", "the adversarial-input matrix"}}},
      {"render",
       "Estimate the photon light on a receiver with each codec",
       {"[OPTIONS] --truth FILE --receiver FILE --exr FILE MAP"},
       {{"map", "MAP"}},
       {{"povcodec render m.ph --truth t.json --receiver r.json --exr m.exr",
         "how far each codec moves the light (t.json, r.json: scenes/mirror.*.json)"},
        {"povcodec render m.ph --exact m.exact --receiver r.json --exr m.exr --png m.png",
         "from POV-Ray's exact directions, with the pictures side by side"}}},
  };
  return kHelp;
}

const CommandHelp* findCommandHelp(const std::string& name) {
  for (const CommandHelp& h : commandHelp())
    if (name == h.name) return &h;
  return nullptr;
}

std::size_t helpWidth() {
  winsize w{};
  if (::isatty(STDOUT_FILENO) && ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 40)
    return std::min<std::size_t>(w.ws_col, 100);
  return 80;
}

std::string wrap(const std::string& text, std::size_t width, std::size_t indent,
                 std::size_t first) {
  std::string out;
  std::size_t column = first;
  std::size_t start = 0;
  bool lineEmpty = true;
  while (start <= text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::string paragraph =
        text.substr(start, newline == std::string::npos ? std::string::npos : newline - start);
    std::istringstream words(paragraph);
    std::string word;
    while (words >> word) {
      if (!lineEmpty && column + 1 + word.size() > width) {
        out += "\n" + std::string(indent, ' ');
        column = indent;
        lineEmpty = true;
      }
      if (!lineEmpty) {
        out += ' ';
        ++column;
      }
      out += word;
      column += word.size();
      lineEmpty = false;
    }
    if (newline == std::string::npos) break;
    out += "\n" + std::string(indent, ' ');
    column = indent;
    lineEmpty = true;
    start = newline + 1;
  }
  return out;
}

namespace {

// The words of a CLI11 set description: "{a,b,c}" (IsMember) or "value in {a->1,b->0} OR
// {1,0}" (CheckedTransformer) give a|b|c; empty when there is no set.
std::string setWords(const std::string& description) {
  const std::size_t open = description.find('{');
  const std::size_t close = description.find('}', open);
  if (open == std::string::npos || close == std::string::npos) return {};
  std::string words;
  std::istringstream items(description.substr(open + 1, close - open - 1));
  std::string item;
  while (std::getline(items, item, ',')) {
    item = item.substr(0, item.find("->"));
    if (!words.empty()) words += '|';
    words += item;
  }
  return words;
}

bool takesValue(const CLI::Option& o) {
  return o.get_expected_max() != 0;
}

std::string optionNames(const CLI::Option& o) {
  std::string names;
  for (const auto& s : o.get_snames()) names += (names.empty() ? "-" : ", -") + s;
  for (const auto& l : o.get_lnames()) names += (names.empty() ? "--" : ", --") + l;
  return names;
}

// One entry of an option list: the names from column 2, the description from column 26 (or
// the next line when the names are longer), wrapped to the width.
std::string entry(const std::string& names, const std::string& description, std::size_t width,
                  std::size_t kColumn = 26) {
  std::string out = "  " + names;
  if (out.size() + 2 > kColumn) {
    out += "\n" + std::string(kColumn, ' ');
  } else {
    out += std::string(kColumn - out.size(), ' ');
  }
  return out + wrap(description, width, kColumn, kColumn) + "\n";
}

std::string optionDescription(const CLI::Option& o) {
  std::string d = o.get_description();
  if (o.get_required() && !o.get_positional()) d += " (required)";
  std::string def = o.get_default_str();
  // A list's default as it is typed ("20,100"), not as CLI11 prints it ("[20,100]").
  if (def.size() > 1 && def.front() == '[' && def.back() == ']')
    def = def.substr(1, def.size() - 2);
  if (!def.empty() && takesValue(o) && d.find("default") == std::string::npos)
    d += " (default: " + def + ")";
  return d;
}

}  // namespace

std::string valueName(const CLI::Option& o) {
  const std::string full = o.get_type_name();
  const std::size_t colon = full.find(':');
  const std::string type = full.substr(0, colon);
  const std::string validators = colon == std::string::npos ? "" : full.substr(colon + 1);
  std::string name = setWords(validators);
  if (name.empty()) name = setWords(type);
  // A name the option was given (type_name("DEG")) over CLI11's own and its validators'.
  const bool cli11Type = type.empty() || type == "TEXT" || type == "INT" || type == "UINT" ||
                         type == "FLOAT" || type == "ENUM" || type == "BOOLEAN";
  if (name.empty() && !cli11Type) name = type;
  if (name.empty()) {
    std::string first = validators.substr(0, validators.find_first_of(" :"));
    if (first == "FILE" || first == "DIR" || first == "PATH" || first == "NUMBER") {
      name = first;
    } else if (type == "INT" || type == "UINT") {
      name = "N";
    } else if (type == "FLOAT") {
      name = "NUMBER";
    } else if (type.empty() || type == "ENUM") {
      name = "TEXT";
    } else {
      name = type;
    }
  }
  // A list named as one ("NAME,...", "MIN,MAX") is not marked again.
  if (o.get_items_expected_max() > 1 && name.find(',') == std::string::npos) name += "...";
  return name;
}

std::string HelpFormatter::make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const {
  return app->get_parent() ? commandHelpText(*app) : rootHelp(*app);
}

std::string HelpFormatter::rootHelp(const CLI::App& app) const {
  std::string out =
      "Usage: povcodec COMMAND [OPTIONS] [ARGS]...\n"
      "       povcodec help COMMAND\n\n" +
      wrap(app.get_description(), width_, 0) + "\n\nCommands:\n";
  for (const CommandHelp& h : commandHelp()) {
    const std::string name = h.name;
    out +=
        "  " + name + std::string(12 - name.size(), ' ') + wrap(h.summary, width_, 14, 14) + "\n";
  }
  out += "\nOptions:\n";
  out += entry("-h, --help", "Print this help and exit (a command's own: COMMAND --help)", width_);
  out += entry("-V, --version", "Print the version and exit", width_);
  out += "\nExit codes (every command):\n";
  out += entry("0", "success: the command did its work and every check held", width_, 5);
  out += entry("1",
               "a check did not hold: compare found a difference beyond its tolerance, stats a "
               "--fail-above limit exceeded, info a map not in kd-tree order",
               width_, 5);
  out += entry("2", "usage error: an unknown option or command, a missing operand, a bad value",
               width_, 5);
  out += entry("3", "bad input or output: a file unreadable, malformed or unwritable", width_, 5);
  out += "\nExamples:\n";
  const std::pair<const char*, const char*> examples[] = {
      {"povcodec convert scene.ph scene.fs264.ph --to fs264", "convert a map to FS264"},
      {"povcodec compare scene.ph scene.fs264.ph", "check the conversion (exit 0: same photons)"},
      {"povcodec stats scene.ph", "what each direction scheme would cost on this map"}};
  for (const auto& [command, what] : examples)
    out += "  " + std::string(command) + "\n" + "      " + wrap(what, width_, 6, 6) + "\n";
  out += "\n" +
         wrap(
             "Run 'povcodec COMMAND --help' or 'povcodec help COMMAND' for a command's options "
             "and examples.",
             width_, 0) +
         "\n";
  return out;
}

std::string HelpFormatter::commandHelpText(const CLI::App& app) const {
  const CommandHelp* h = findCommandHelp(app.get_name());
  const std::string name = "povcodec " + app.get_name();
  std::string out;
  if (h) {
    for (std::size_t i = 0; i < h->synopsis.size(); ++i)
      out += std::string(i == 0 ? "Usage: " : "       ") + name + " " + h->synopsis[i] + "\n";
  } else {
    out += "Usage: " + name + " [OPTIONS]\n";
  }
  out += "\n";
  out += wrap(app.get_description(), width_, 0) + "\n";

  const auto positionals =
      app.get_options([](const CLI::Option* o) { return o->get_positional(); });
  if (!positionals.empty()) {
    out += "\nArguments:\n";
    for (const CLI::Option* o : positionals) {
      std::string shown = o->get_name();
      if (h)
        for (const auto& [cli11, synopsis] : h->operands)
          if (shown == cli11) shown = synopsis;
      out += entry(shown, o->get_description(), width_);
    }
  }
  out += "\nOptions:\n";
  for (const CLI::Option* o : app.get_options(
           [](const CLI::Option* o) { return o->nonpositional() && !o->get_group().empty(); })) {
    std::string names = optionNames(*o);
    if (takesValue(*o)) names += " " + valueName(*o);
    out += entry(names, optionDescription(*o), width_);
  }
  if (!app.get_footer().empty()) out += "\n" + wrap(app.get_footer(), width_, 0) + "\n";
  if (h && !h->examples.empty()) {
    out += "\nExamples:\n";
    for (const auto& [command, what] : h->examples)
      out += "  " + std::string(command) + "\n" + "      " + wrap(what, width_, 6, 6) + "\n";
  }
  return out;
}

std::string closestWord(const std::string& word, const std::vector<std::string>& candidates) {
  // Optimal string alignment distance: insertions, deletions, substitutions and transpositions
  // of neighbours ("covnert") each cost one.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  };
  auto bare = [](const std::string& s) {
    return s.substr(std::min(s.find_first_not_of('-'), s.size()));
  };
  const std::string w = bare(word);
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(1, w.size() / 3) + 1;
  std::vector<std::string> prefixed;
  for (const std::string& c : candidates) {
    const std::size_t k = distance(w, bare(c));
    if (k < bestDistance) {
      bestDistance = k;
      best = c;
    }
    if (w.size() >= 2 && bare(c).rfind(w, 0) == 0) prefixed.push_back(c);
  }
  if (best.empty() && prefixed.size() == 1) best = prefixed.front();
  return best;
}

std::string unknownCommandMessage(const std::string& word) {
  std::vector<std::string> names{"help"};
  for (const CommandHelp& h : commandHelp()) names.push_back(h.name);
  const std::string close = closestWord(word, names);
  return "unknown command '" + word + "'" +
         (close.empty() ? "" : " (did you mean '" + close + "'?)") + "; see povcodec --help";
}

namespace {

// The option `token` names ("--too=x" names "--too", "-x5" names "-x"), or empty when it is
// not an option (an operand, '-' for standard input, a negative number).
std::string optionToken(const std::string& token) {
  if (token.size() < 2 || token[0] != '-') return {};
  if (token[1] == '-') return token.size() == 2 ? "" : token.substr(0, token.find('='));
  if (std::isdigit(static_cast<unsigned char>(token[1])) || token[1] == '.') return {};
  return token.substr(0, 2);
}

std::vector<std::string> optionNamesOf(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options(
           [](const CLI::Option* o) { return o->nonpositional() && !o->get_group().empty(); })) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

const CLI::Option* optionNamed(const CLI::App& app, const std::string& name) {
  for (const CLI::Option* o : app.get_options())
    if (o->check_name(name) || o->get_name() == name) return o;
  return nullptr;
}

}  // namespace

std::string usageMessage(const CLI::App& root, const CLI::ParseError& error) {
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : root.get_subcommands()) command = sub;
  const CLI::App& app = command ? *command : root;
  const std::string name = command ? "povcodec " + command->get_name() : std::string("povcodec");
  const std::string seeHelp = "; see " + name + " --help";
  const CommandHelp* h = command ? findCommandHelp(command->get_name()) : nullptr;

  // An unknown option first: CLI11 reports a missing --to or operand before it, but the
  // unknown word is the mistake ("convert a b --too fs264").
  std::vector<std::string> extras = root.remaining(false);
  if (command)
    for (const std::string& s : command->remaining(false)) extras.push_back(s);
  for (const std::string& token : extras) {
    const std::string option = optionToken(token);
    if (option.empty()) continue;
    const std::string close = closestWord(option, optionNamesOf(app));
    return "unknown option '" + option + "'" +
           (close.empty() ? "" : " (did you mean '" + close + "'?)") + seeHelp;
  }

  const std::string what = error.what();
  if (dynamic_cast<const CLI::RequiredError*>(&error)) {
    // "files is required", "--to is required": the synopsis's name of an operand.
    const std::string opt = what.substr(0, what.find(' '));
    std::string shown = opt;
    if (h)
      for (const auto& [cli11, synopsis] : h->operands)
        if (opt == cli11) shown = synopsis;
    if (const CLI::Option* o = optionNamed(app, opt); o && !o->get_positional()) {
      std::string value = takesValue(*o) ? " " + valueName(*o) : std::string();
      return "missing option " + opt + value + seeHelp;
    }
    if (shown != opt || (h && h->operands.empty()))
      return "missing operand " + shown + " (usage: " + name + " " +
             (h ? h->synopsis.front() : "[OPTIONS]") + ")" + seeHelp;
    if (!command) return "a command is required" + seeHelp;
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    const std::string first = extras.empty() ? std::string() : extras.front();
    return "unexpected operand '" + first + "'" +
           (h ? " (usage: " + name + " " + h->synopsis.front() + ")" : std::string()) + seeHelp;
  }
  if (dynamic_cast<const CLI::ValidationError*>(&error) ||
      dynamic_cast<const CLI::ConversionError*>(&error)) {
    // CLI11 says "--legacy-decode: Check ..." or "Could not convert: --count = x": name the
    // option, the words or kind of value it takes, and nothing of CLI11's own wording.
    for (const CLI::Option* o : app.get_options()) {
      if (o->get_positional() && !o->nonpositional()) continue;
      const std::string names = o->get_name();
      bool mentioned = false;
      for (const auto& l : o->get_lnames())
        mentioned |= what.find("--" + l + ":") != std::string::npos ||
                     what.find("--" + l + " ") != std::string::npos || what.rfind("--" + l, 0) == 0;
      if (!mentioned) continue;
      std::string value;
      for (const std::string& r : o->results()) value = r;
      const std::string option = "--" + o->get_lnames().front();
      const std::string words = valueName(*o);
      const bool choice = words.find('|') != std::string::npos;
      // A validator of ours says why in words ("'nan' is not a finite number >= 0"): kept.
      const std::size_t why = what.find(": ");
      if (!choice && why != std::string::npos && what.find('{') == std::string::npos &&
          what.find("->") == std::string::npos && what.find("Check") == std::string::npos)
        return "invalid value for " + option + ": " + what.substr(why + 2) + seeHelp;
      return "invalid value" + (value.empty() ? std::string() : " '" + value + "'") + " for " +
             option + " (" + (choice ? "choose " : "expected ") + words + ")" + seeHelp;
    }
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error)) {
    for (const CLI::Option* o : app.get_options())
      for (const auto& l : o->get_lnames())
        if (what.find("--" + l) != std::string::npos)
          return "option --" + l + " needs a value (" + valueName(*o) + ")" + seeHelp;
  }
  if (!command && dynamic_cast<const CLI::RequiredError*>(&error))
    return "a command is required" + seeHelp;
  // Anything else CLI11 can report (an excluded pair, a count of values): its own line.
  return what + seeHelp;
}

}  // namespace povcodec::cli
