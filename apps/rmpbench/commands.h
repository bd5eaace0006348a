#pragma once
/// Subcommands of the rmpbench CLI: each add*Command registers its options on `sub` and sets
/// `action`, run after parsing. An action returns the process exit code; InputError and
/// ResourceError escape to main, which prints one line and exits non-zero.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace rmpbench::cli {

using Action = std::function<int()>;

/// A hint for positional arguments a command did not expect, given them as typed ("did you mean
/// -o x.csv?"); "" for none. Set by a command on its `sub` (setExtraArgumentsHint), appended by
/// main to its "unexpected argument 'x'" line.
using ExtraArgumentsHint = std::function<std::string(const std::vector<std::string>& extras)>;
void setExtraArgumentsHint(const CLI::App& sub, ExtraArgumentsHint hint);

void addWorldCommand(CLI::App& sub, Action& action);      ///< rmpbench world
void addMapCommand(CLI::App& sub, Action& action);        ///< rmpbench map
void addPolicyCommand(CLI::App& sub, Action& action);     ///< rmpbench policy
void addRunCommand(CLI::App& sub, Action& action);        ///< rmpbench run
void addPlannersCommand(CLI::App& sub, Action& action);   ///< rmpbench planners
void addBenchCommand(CLI::App& sub, Action& action);      ///< rmpbench bench
void addRenderCommand(CLI::App& sub, Action& action);     ///< rmpbench render
void addCompareCommand(CLI::App& sub, Action& action);    ///< rmpbench compare
void addExportCommand(CLI::App& sub, Action& action);     ///< rmpbench export
void addReproduceCommand(CLI::App& sub, Action& action);  ///< rmpbench reproduce
void addMergeCommand(CLI::App& sub, Action& action);      ///< rmpbench merge
void addLidarCommand(CLI::App& sub, Action& action);      ///< rmpbench lidar

}  // namespace rmpbench::cli
