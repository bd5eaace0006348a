// Too small to fail (success_power.h): a gate whose cells cannot reach significance says so.
#include "success_power.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "rmpbench/core/counted.h"
#include "rmpbench/regress/hypothesis.h"
#include "rmpbench/regress/run_data.h"

namespace rmpbench {

double smallestSuccessP(bool paired, long base_trials, long out_trials) {
  if (paired) return binomialHalf(base_trials, base_trials).greater;
  // Rows: OUT, BASE; columns: successes, failures (as compare's Fisher test).
  return fisherExact(0, out_trials, base_trials, 0).less;
}

namespace {

/// The smallest size (worlds where paired, trials per run where not) whose most extreme drop
/// is below `threshold`; 0 past 1000.
long sizeNeeded(bool paired, double threshold) {
  for (long n = 1; n <= 1000; ++n)
    if (smallestSuccessP(paired, n, n) < threshold) return n;
  return 0;
}

std::string sizeText(bool paired, long n) {
  return paired ? counted(n, "world") : counted(n, "trial") + " per run, not paired";
}

}  // namespace

std::string cellText(const nlohmann::json& c) {
  std::string s = c["planner"].get<std::string>() + " at " +
                  std::to_string(c["obstacles"].get<int>()) + " obstacles";
  if (c.contains("point")) s += " (" + sweepPointText(c["point"]) + ")";
  return s;
}

nlohmann::json successPower(nlohmann::json& cells, double alpha, size_t family_size,
                            nlohmann::json& warnings) {
  if (family_size == 0) return nullptr;
  const double threshold = alpha / static_cast<double>(family_size);
  nlohmann::json listed = nlohmann::json::array();
  size_t tested = 0;
  double min_p = 1;
  bool any_paired = false, any_unpaired = false, one_size = true;
  long first_n = -1;
  bool first_paired = false;
  for (auto& c : cells) {
    nlohmann::json& s = c["success"];
    if (!s.value("gated", false) || !s.contains("p_worse")) continue;
    ++tested;
    const bool paired = s.value("paired", false);
    const long b_n = s["base"]["trials"], o_n = s["out"]["trials"];
    const double p = smallestSuccessP(paired, b_n, o_n);
    s["min_p_worse"] = p;
    if (p < threshold) continue;
    nlohmann::json entry = {{"planner", c["planner"]}, {"obstacles", c["obstacles"]}};
    if (c.contains("point")) entry["point"] = c["point"];
    entry["paired"] = paired;
    entry["trials"] = {{"base", b_n}, {"out", o_n}};
    entry["min_p_worse"] = p;
    listed.push_back(entry);
    min_p = std::min(min_p, p);
    (paired ? any_paired : any_unpaired) = true;
    const long n = std::min(b_n, o_n);
    if (first_n < 0) {
      first_n = n;
      first_paired = paired;
    } else if (n != first_n || paired != first_paired) {
      one_size = false;
    }
    one_size = one_size && b_n == o_n;
  }
  if (listed.empty()) return nullptr;
  // "success: 15 of 15 cells are too small to show a significant drop (3 worlds each: rmp-ray at
  // 10 obstacles, ...); a drop is significant from 7 worlds at alpha 0.05 with Holm over 15 tests"
  std::string examples;
  for (size_t i = 0; i < std::min<size_t>(listed.size(), 3); ++i)
    examples += (i ? ", " : "") + cellText(listed[i]);
  if (listed.size() > 3) examples += ", ...";
  std::string from;
  for (const bool paired : {true, false}) {
    if (!(paired ? any_paired : any_unpaired)) continue;
    const long n = sizeNeeded(paired, threshold);
    from += (from.empty() ? "" : "; ") +
            (n > 0 ? "from " + (paired ? counted(n, "world")
                                       : counted(n, "trial") + " per run (not paired)")
                   : std::string("from no size up to 1000"));
  }
  char a[32];
  std::snprintf(a, sizeof(a), "%g", alpha);
  warnings.push_back("success: " + std::to_string(listed.size()) + " of " +
                     counted(tested, "cell") + (listed.size() == 1 ? " is" : " are") +
                     " too small to show a significant drop (" +
                     (one_size ? sizeText(first_paired, first_n) + (first_paired ? " each: " : ": ")
                               : std::string()) +
                     examples + "); a drop is significant " + from + " at alpha " + a +
                     " with Holm over " + counted(family_size, "test"));
  return {{"metric", "success"},    {"cells", listed},
          {"of", tested},           {"min_p_worse", min_p},
          {"threshold", threshold}, {"family_size", family_size},
          {"alpha", alpha},         {"all", listed.size() == tested}};
}

}  // namespace rmpbench
