#pragma once
/// The display-width table helpers of rmpbench/core/text_table.h, as the commands name them.
#include "rmpbench/core/text_table.h"

namespace rmpbench::cli {

using rmpbench::codePointWidth;
using rmpbench::columnWidths;
using rmpbench::displayWidth;
using rmpbench::padded;
using rmpbench::paddedLeft;
using rmpbench::tableRow;

}  // namespace rmpbench::cli
