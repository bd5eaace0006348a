// rmpbench: batch simulation and benchmarking of RMP raycasting obstacle avoidance.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <map>
#include <new>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/params.h"
#include "rmpbench/core/system.h"

namespace rmpbench::cli {
namespace {
std::map<const CLI::App*, ExtraArgumentsHint>& extraArgumentsHints() {
  static std::map<const CLI::App*, ExtraArgumentsHint> hints;
  return hints;
}
}  // namespace

void setExtraArgumentsHint(const CLI::App& sub, ExtraArgumentsHint hint) {
  extraArgumentsHints()[&sub] = std::move(hint);
}
}  // namespace rmpbench::cli

namespace {

/// The hint the command `sub` set for unexpected positional arguments, "" if none.
std::string extraArgumentsHint(const CLI::App* sub, const std::vector<std::string>& extras) {
  const auto& hints = rmpbench::cli::extraArgumentsHints();
  const auto it = hints.find(sub);
  return it == hints.end() ? std::string() : it->second(extras);
}

struct Entry {
  const char* name;
  const char* help;
  void (*add)(CLI::App&, rmpbench::cli::Action&);
};

const std::vector<Entry>& entries() {
  using namespace rmpbench::cli;
  static const std::vector<Entry> list = {
      {"world", "generate a random CSG world file", addWorldCommand},
      {"map", "voxelize a world into occupancy / ESDF / TSDF", addMapCommand},
      {"policy", "evaluate the ray policy once at a state", addPolicyCommand},
      {"run", "run an experiment (trials of every planner)", addRunCommand},
      {"planners", "list planners and their parameters", addPlannersCommand},
      {"bench", "measure policy evaluation rates and map build times", addBenchCommand},
      {"compare", "did a run get significantly worse than a baseline?", addCompareCommand},
      {"export", "export a run as OMPL benchmark logs or a CSV table", addExportCommand},
      {"reproduce", "run the paper's protocol and write REPORT.md", addReproduceCommand},
      {"merge", "combine shards / resumed runs of one experiment into one run", addMergeCommand},
      {"lidar", "one LiDAR-planner trial in a built-in scenario", addLidarCommand},
#ifdef RMPBENCH_WITH_RENDER
      {"render", "render a world and trajectories to PNG (off-screen)", addRenderCommand},
#endif
  };
  return list;
}

/// One line: newlines of a message (CLI11's, or a nested one) become "; ".
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (size_t i; (i = s.find('\n')) != std::string::npos;) s.replace(i, 1, "; ");
  return s;
}

/// "numbers" for an option of CLI11 type FLOAT ("FLOAT:finite" with a validator), "integers"
/// for INT/UINT, "values" otherwise.
std::string valuesWord(const CLI::Option* opt) {
  const std::string type =
      opt ? opt->get_type_name().substr(0, opt->get_type_name().find(':')) : "";
  if (type == "FLOAT" || type == "NUMBER") return "numbers";
  if (type == "INT" || type == "UINT") return "integers";
  return "values";
}

/// "expected 3 numbers", "expected at least 1 number", "expected 1 to 16 numbers".
std::string expectedCount(const CLI::Option* opt, int fallback) {
  const int lo = opt ? opt->get_expected_min() : fallback;
  const int hi = opt ? opt->get_expected_max() : fallback;
  std::string word = valuesWord(opt);
  if (hi <= 1 && word.back() == 's') word.pop_back();
  if (lo == hi) return "expected " + std::to_string(lo) + " " + word;
  if (hi >= (1 << 20)) return "expected at least " + std::to_string(lo) + " " + word;
  return "expected " + std::to_string(lo) + " to " + std::to_string(hi) + " " + word;
}

/// The items of a CLI11 list of arguments it did not expect, in the order typed: options
/// ("--frobnicate") apart from positional arguments.
std::string unexpected(const std::vector<std::string>& items, const CLI::App* sub) {
  std::vector<std::string> options, args;
  for (const auto& x : items) {
    const bool number =
        !x.empty() && (std::isdigit(static_cast<unsigned char>(x[0])) ||
                       (x.size() > 1 && x[0] == '-' &&
                        (std::isdigit(static_cast<unsigned char>(x[1])) || x[1] == '.')));
    (x.size() > 1 && x[0] == '-' && !number ? options : args).push_back(x);
  }
  auto quoted = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "'" : ", '") + x + "'";
    return s;
  };
  if (!options.empty()) {
    std::string m = (options.size() > 1 ? "unknown options " : "unknown option ") + quoted(options);
    if (options.size() == 1 && sub) {  // "did you mean --esdf-npy?"
      std::vector<std::string> names;
      for (const CLI::Option* o : sub->get_options())
        for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      const std::string typed = options[0].substr(0, options[0].find('='));
      const std::string near = rmpbench::nearestName(typed, names);
      if (!near.empty()) m += " (did you mean " + near + "?)";
    }
    return m;
  }
  const std::string hint = extraArgumentsHint(sub, args);  // "did you mean -o x.csv?"
  return (args.size() > 1 ? "unexpected arguments " : "unexpected argument ") + quoted(args) +
         (hint.empty() ? "" : " (" + hint + ")");
}

/// CLI11's parse errors in our words (docs/architecture.md "Errors"): "unknown option
/// '--frobnicate'", not "The following argument was not expected: --frobnicate"; "--position:
/// expected 3 numbers, got 2", not "At least 3 required but received 2"; "--gate: missing its
/// value", not "1 required TEXT missing"; "run: missing argument 'experiment'", not "experiment is
/// required". Our validators' words (cli_checks.h) are kept; CLI::IsMember's are ours too.
/// Anything else stays as CLI11 wrote it.
std::string inOurWords(const CLI::ParseError& e, const CLI::App* sub, const char* sub_name) {
  const std::string m = e.what();
  auto option = [&](const std::string& name) -> const CLI::Option* {
    if (!sub) return nullptr;
    for (const CLI::Option* o : sub->get_options())
      if (o->get_name() == name || o->check_name(name)) return o;
    return nullptr;
  };
  std::smatch g;
  // Unknown options are the likelier cause of any other error (a required option missing
  // because it was misspelt): named first, as the extras error would.
  if (sub && !sub->remaining().empty()) return unexpected(sub->remaining(), sub);
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const auto colon = m.find(": ");
    std::vector<std::string> items;
    std::istringstream in(colon == std::string::npos ? "" : m.substr(colon + 2));
    for (std::string x; in >> x;) items.insert(items.begin(), x);  // CLI11 lists them reversed
    if (!items.empty()) return unexpected(items, sub);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    static const std::regex received(
        "^(\\S+): At (least|Most) (\\d+) required but received (\\d+)$");
    static const std::regex missing("^(\\S+): (\\d+) required .* missing$");
    if (std::regex_match(m, g, received)) {
      const CLI::Option* o = option(g[1]);
      return g[1].str() + ": " + expectedCount(o, std::stoi(g[3])) + ", got " + g[4].str();
    }
    if (std::regex_match(m, g, missing)) {
      const CLI::Option* o = option(g[1]);
      if (o == nullptr || o->get_expected_max() <= 1) return g[1].str() + ": missing its value";
      return g[1].str() + ": " + expectedCount(o, std::stoi(g[2])) + ", got none";
    }
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    static const std::regex required("^(\\S+) is required$");
    if (std::regex_match(m, g, required)) {
      const std::string name = g[1];
      if (name.rfind("-", 0) == 0) return name + ": required, not given";
      if (sub_name) return std::string(sub_name) + ": missing argument '" + name + "'";
    }
  }
  if (dynamic_cast<const CLI::ValidationError*>(&e)) {  // CLI::IsMember: "tpu not in {cpu,gpu}"
    static const std::regex member("^(\\S+): (.*) not in \\{(.*)\\}$");
    if (std::regex_match(m, g, member)) {
      std::vector<std::string> names;
      std::istringstream items(g[3].str());
      for (std::string x; std::getline(items, x, ',');) names.push_back(x);
      return g[1].str() + ": unknown value '" + g[2].str() + "' " +
             rmpbench::expectedOneOf(g[2], names);
    }
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    static const std::regex convert("^Could not convert: (\\S+) = (.*)$");
    static const std::regex flag("^(\\S+): too many inputs for a flag$");
    static const std::regex boolean("^(\\S+): Should be true/false or a number$");
    if (std::regex_match(m, g, convert)) {
      const CLI::Option* o = option(g[1]);
      std::string word = valuesWord(o);
      word = word == "numbers" ? "a number" : word == "integers" ? "an integer" : "a value";
      return g[1].str() + ": expected " + word + ", got '" + g[2].str() + "'";
    }
    if (std::regex_match(m, g, flag)) return g[1].str() + ": a flag, takes no value";
    if (std::regex_match(m, g, boolean))
      return g[1].str() + ": expected true or false (or a number)";
  }
  return m;
}

/// Help text in which each option's description reads on its own: CLI11 writes "Needs:" and
/// "Excludes:" into the option's left column, where a short option ran into its description
/// ("--json Excludes: --markdown print the report as JSON"); here they end the description,
/// "(not with --markdown)", "(needs --render)".
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    std::string out;
    if (opt->get_type_size() != 0) {
      if (!opt->get_type_name().empty()) out += " " + get_label(opt->get_type_name());
      if (!opt->get_default_str().empty()) out += "=" + opt->get_default_str();
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size)
        out += " ...";
      else if (opt->get_expected_min() > 1)
        out += " x " + std::to_string(opt->get_expected());
      if (opt->get_required()) out += " " + get_label("REQUIRED");
    }
    if (!opt->get_envname().empty())
      out += " (" + get_label("Env") + ":" + opt->get_envname() + ")";
    return out;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    // Names sorted: CLI11 keeps them in sets of pointers, an order that varies between runs.
    auto names = [](const std::set<CLI::Option*>& set, const char* last) {
      std::vector<std::string> v;
      for (const CLI::Option* o : set) v.push_back(o->get_name());
      std::sort(v.begin(), v.end());
      std::string s;
      for (size_t i = 0; i < v.size(); ++i)
        s += (i == 0 ? "" : i + 1 == v.size() ? last : ", ") + v[i];
      return s;
    };
    std::string d = opt->get_description(), tail;
    if (!opt->get_needs().empty()) tail = "needs " + names(opt->get_needs(), " and ");
    if (!opt->get_excludes().empty())
      tail += (tail.empty() ? "" : "; ") + std::string("not with ") +
              names(opt->get_excludes(), " or ");
    if (tail.empty()) return d;
    return d.empty() ? tail : d + " (" + tail + ")";
  }
};

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "rmpbench: error: %s\n", oneLine(message).c_str());
  return code;
}

/// Exit codes (docs/architecture.md): 2 for every command-line and input error, whatever CLI11's
/// own code for it; 3 a missing resource; 4 anything else.
int usageError(const std::string& message, const char* sub) {
  const std::string help = sub ? std::string("rmpbench ") + sub + " --help" : "rmpbench --help";
  return fail(2, message + " (see '" + help + "')");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmpbench " + rmpbench::buildVersion() +
               ": reactive obstacle avoidance with raycasting RMPs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", rmpbench::buildVersion());
  app.formatter(std::make_shared<HelpFormatter>());  // before the commands: they copy it
  std::vector<rmpbench::cli::Action> actions(entries().size());
  std::vector<CLI::App*> subs;
  for (size_t i = 0; i < entries().size(); ++i) {
    subs.push_back(app.add_subcommand(entries()[i].name, entries()[i].help));
    entries()[i].add(*subs.back(), actions[i]);
  }
  // The subcommand is the first argument: name an unknown one (CLI11 says only that a
  // subcommand is required) and say which --help to read.
  const char* sub = nullptr;
  std::string list;
  std::vector<std::string> names;
  for (const Entry& e : entries()) {
    list += std::string(list.empty() ? "" : ", ") + e.name;
    names.push_back(e.name);
    if (argc > 1 && std::string(argv[1]) == e.name) sub = e.name;
  }
  // "runn" -> did you mean 'run'? (as for options and enum values).
  auto unknownCommand = [&](const std::string& typed) {
    const std::string near = rmpbench::nearestName(typed, names);
    return usageError("unknown command '" + typed + "' (" +
                          (near.empty() ? "" : "did you mean '" + near + "'? ") +
                          "commands: " + list + ")",
                      nullptr);
  };
  if (argc == 1) return usageError("no command given (commands: " + list + ")", nullptr);
  // `rmpbench help [COMMAND]`: the same text as `rmpbench [COMMAND] --help`.
  if (std::string(argv[1]) == "help") {
    app.name(argv[0]);  // as the parse names it for --help
    if (argc == 2) {
      std::printf("%s", app.help().c_str());
      return 0;
    }
    if (argc > 3)
      return usageError("help: expected one command, got " + std::to_string(argc - 2), nullptr);
    for (CLI::App* s : subs)
      if (s->get_name() == argv[2]) {
        std::printf("%s", s->help(argv[0]).c_str());
        return 0;
      }
    return unknownCommand(argv[2]);
  }
  if (argv[1][0] != '-' && sub == nullptr) return unknownCommand(argv[1]);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    if (sub == nullptr)  // an option before any command: CLI11 would say a command is required
      return usageError(std::string("unknown option '") + argv[1] + "' (commands: " + list + ")",
                        nullptr);
    return usageError(inOurWords(e, app.get_subcommand(sub), sub), sub);
  }
  try {
    for (size_t i = 0; i < subs.size(); ++i)
      if (subs[i]->parsed() && actions[i]) return actions[i]();
    return 0;
  } catch (const rmpbench::ReadStopped&) {
    // A stop (SIGINT/SIGTERM) while a long command read its input; `run` says it in its words.
    std::fprintf(stderr, "rmpbench: interrupted while reading the input; nothing written\n");
    return 130;
  } catch (const rmpbench::UsageError& e) {
    // A command-line error the command finds itself (a combination of options, a filter that
    // matches no case, --shard 0/4): it ends with the --help to read, as the parser's own errors
    // do. Any other input error (a file's, a field's) does not.
    return usageError(e.what(), sub);
  } catch (const rmpbench::InputError& e) {
    return fail(2, e.what());
  } catch (const rmpbench::ResourceError& e) {
    return fail(3, e.what());
  } catch (const std::bad_alloc&) {
    return fail(3, "out of memory");
  } catch (const std::exception& e) {
    return fail(4, e.what());
  }
}
