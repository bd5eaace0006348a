#pragma once
/// One declaration per parameter set, in the spirit of Drake's `Serialize(Archive*)`: an options
/// struct declares each parameter once, in a free function next to the struct,
///
///   template <class V> void visitParams(V& v, SimSettings& s) {
///     v.field("dt_s", s.dt_s, Range{1e-5, 10}, "s", "integration step");
///     v.choice("integrator", s.integrator, {{"trapezoidal", Integrator::Trapezoidal}, ...}, doc);
///     v.flag("normalize_by_rays", s.normalize, doc);
///   }
///
/// and visitors (param_archive.h, host only) derive the ParamSchema (defaults = the values of the
/// struct visited), read validated ParamValues into the struct, write it as resolved JSON and
/// range-check it. This header has no JSON and no std::string: it is included by headers that
/// nvcc compiles (the visitors are templates that device code never instantiates).
#include <initializer_list>
#include <limits>

namespace rmpbench {

/// Numeric range of a parameter; bounds inclusive unless marked open. Default: unbounded.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< min itself is outside the range
  bool max_open = false;  ///< max itself is outside the range

  /// (lo, hi]: strictly above lo (e.g. a length that must be > 0).
  static constexpr Range above(double lo, double hi = std::numeric_limits<double>::infinity()) {
    return Range{lo, hi, true, false};
  }
  /// [lo, hi].
  static constexpr Range atLeast(double lo, double hi = std::numeric_limits<double>::infinity()) {
    return Range{lo, hi, false, false};
  }
  /// The one range test used by schema parsing and struct validation alike (NaN is outside).
  constexpr bool contains(double x) const {
    return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max);
  }
};

/// One named alternative of a choice parameter (an enum value, or a bool such as a lookup mode).
template <class E>
struct ChoiceOf {
  const char* name;
  E value;
};

/// Keeps the choice list out of template argument deduction (E comes from the member).
template <class T>
struct NonDeduced {
  using type = T;
};
template <class E>
using ChoiceList = std::initializer_list<ChoiceOf<typename NonDeduced<E>::type>>;

}  // namespace rmpbench
