#pragma once
/// Number text of the one-line messages (errors, warnings): one formatter for every library.
#include <string>

namespace rmpbench {

/// `x` as printf's %g writes it (6 significant digits, no trailing zeros: "0.2", "1e-05").
std::string gText(double x);

}  // namespace rmpbench
