#pragma once
/// Hypothesis tests used by `rmpbench compare` (docs/formats.md, "rmpbench compare"): Fisher's
/// exact test on a 2×2 table, McNemar's exact test (the binomial test on the discordant pairs),
/// the Mann-Whitney U rank test, the Wilcoxon signed-rank test of paired values and Holm's
/// step-down correction.
/// Reference values of each are in tests/regress/test_hypothesis.cpp.
#include <string>
#include <vector>

namespace rmpbench {

/// p-values of Fisher's exact test on the table [[a, b], [c, d]], conditioned on its margins.
/// Under the null, a is hypergeometric. `less`: P(A <= a) (the first row's share of the first
/// column is smaller than expected); `greater`: P(A >= a); `two_sided`: the sum of the
/// probabilities of every table no more probable than the observed one (relative tolerance
/// 1e-7, as R's fisher.test).
struct FisherResult {
  double less = 1, greater = 1, two_sided = 1;
};
FisherResult fisherExact(long a, long b, long c, long d);

/// The exact binomial test of k successes in n draws against p = 1/2 (scipy.stats.binomtest(k, n,
/// 0.5)): `less` P(X <= k), `greater` P(X >= k), `two_sided` min(1, 2 min(less, greater)) (for
/// p = 1/2 the same as summing every outcome no more probable than k). n = 0 gives 1, 1, 1.
/// McNemar's exact test of paired binary outcomes is this test on the discordant pairs: k pairs
/// with only the first member successful of n discordant pairs.
struct BinomialResult {
  double less = 1, greater = 1, two_sided = 1;
};
BinomialResult binomialHalf(long k, long n);

/// Mann-Whitney U test of sample x against sample y. u = U of x: the number of pairs (xi, yj)
/// with xi > yj, ties counting ½ (so U_x + U_y = nx·ny). `less`: p for the alternative that x
/// is stochastically smaller than y; `greater`: larger; `two_sided`: either. `exact` when
/// neither sample has ties and min(nx, ny) <= 8 (the permutation distribution of U), else the
/// normal approximation with tie correction and continuity correction 0.5 (scipy's
/// "asymptotic" method). Both samples must be non-empty.
struct MannWhitneyResult {
  double u = 0;
  double less = 1, greater = 1, two_sided = 1;
  bool exact = false;
};
MannWhitneyResult mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

/// Wilcoxon signed-rank test of paired values: the differences d_i = x_i − y_i (x, y of equal
/// size). Zero differences are dropped (SciPy's zero_method='wilcox', as R's wilcox.test); the
/// n others are ranked by |d| (midranks for ties) and w_plus is the sum of the ranks of the
/// positive ones. `less`: p for the alternative that x tends to be smaller than y (P(W+ <=
/// w_plus)); `greater`: larger; `two_sided`: min(1, 2 min(less, greater)). `exact` (the
/// distribution of W+ over the 2^n sign assignments) when 1 <= n <= 50, no |d| are tied and no
/// difference was zero (R's and SciPy's rule); else the normal approximation with mean n(n+1)/4,
/// variance n(n+1)(2n+1)/24 − Σ(t³ − t)/48 over groups of t tied |d|, and continuity correction 0.5
/// (scipy.stats.wilcoxon(x, y, zero_method='wilcox', correction=True, method='approx')). n = 0
/// (every difference zero, or no pair) gives 1, 1, 1: no evidence either way.
struct WilcoxonResult {
  double w_plus = 0;
  long n_nonzero = 0, n_zero = 0;  ///< differences ranked, differences dropped as zero
  double less = 1, greater = 1, two_sided = 1;
  bool exact = false;
};
WilcoxonResult wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjustment: adjusted p_(i) = max over j <= i of min(1, (m - j + 1) p_(j)),
/// p sorted ascending; returned in the input's order. Rejecting adjusted p < α controls the
/// family-wise error rate at α.
std::vector<double> holmAdjust(const std::vector<double>& p);

/// Standard normal CDF.
double normalCdf(double z);

}  // namespace rmpbench
