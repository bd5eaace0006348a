#pragma once
/// Number text of the one-line messages (errors, warnings): one formatter for every library.
#include <string>

namespace rmpbench {

/// `x` as printf's %g writes it (6 significant digits, no trailing zeros: "0.2", "1e-05").
std::string gText(double x);

/// `x` in the %g style with as many significant digits as it takes to read back as `x`: gText's
/// text wherever 6 digits are exact ("0.2", "1e+300"), more where they are not ("1000000.5", not
/// "1e+06"): for a message whose value sits next to its bound.
std::string gTextExact(double x);

}  // namespace rmpbench
