// Reference tests of the hypothesis tests of `rmpbench compare` (lib/regress/hypothesis.h).
// Reference values: hand-computed where stated, otherwise computed independently with SciPy
// 1.10.1 (scipy.stats.fisher_exact, scipy.stats.mannwhitneyu; the calls are quoted). The
// Wilcoxon signed-rank test's exact p-values are checked against an enumeration of all 2^n sign
// assignments written here (exact p-values are sums of integer counts over 2^n, exact in doubles,
// so compared exactly), and its approximation against z values worked out in the comments.
// Tolerance: 1e-9 relative (the values are quoted to 12 significant digits; the implementation sums
// hypergeometric terms from lgamma, good to ~1e-13).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rmpbench/regress/hypothesis.h"

using namespace rmpbench;

namespace {

void expectRel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::fabs(want))) << what;
}

/// P(W+ <= w) and P(W+ >= w) for ranks 1..n by enumerating the 2^n sign assignments (W+ = the
/// sum of the ranks given a + sign): independent of the library's generating-function counts.
std::pair<double, double> enumerateSignedRank(int n, double w) {
  long le = 0, ge = 0;
  for (long mask = 0; mask < (1L << n); ++mask) {
    double s = 0;
    for (int i = 0; i < n; ++i)
      if (mask >> i & 1) s += i + 1;
    le += s <= w ? 1 : 0;
    ge += s >= w ? 1 : 0;
  }
  const double total = std::ldexp(1.0, n);
  return {le / total, ge / total};
}

struct FisherCase {
  long a, b, c, d;
  double two, less, greater;
};

}  // namespace

TEST(Fisher, LadyTastingTeaByHand) {
  // [[3, 1], [1, 3]]: P(A=3) = C(4,3)C(4,1)/C(8,4) = 16/70, P(A=4) = 1/70, P(A=2) = 36/70.
  const FisherResult r = fisherExact(3, 1, 1, 3);
  expectRel(r.greater, 17.0 / 70, "greater");
  expectRel(r.less, 69.0 / 70, "less");
  expectRel(r.two_sided, 34.0 / 70, "two-sided");  // tables 0, 1, 3, 4 (each <= 16/70)
}

TEST(Fisher, MatchesScipy) {
  // scipy.stats.fisher_exact(t, alternative=...)[1] for t = [[a, b], [c, d]].
  const FisherCase cases[] = {
      {1, 9, 11, 3, 0.00275945618522, 0.00137972809261, 0.999966348095},
      {0, 5, 5, 0, 0.00793650793651, 0.00396825396825, 1},
      {18, 2, 12, 8, 0.0648331616074, 0.995819132916, 0.0324165808037},
      {45, 5, 30, 20, 0.000966843203063, 0.999928320896, 0.000483421601531},
      {7, 13, 7, 13, 1, 0.629473188428, 0.629473188428},
      {0, 20, 0, 20, 1, 1, 1},
      {100, 0, 90, 10, 0.00154205212544, 1, 0.000771026062718},
  };
  for (const auto& k : cases) {
    const FisherResult r = fisherExact(k.a, k.b, k.c, k.d);
    const std::string t = std::to_string(k.a) + "," + std::to_string(k.b) + "," +
                          std::to_string(k.c) + "," + std::to_string(k.d);
    // SciPy's values are printed to 12 digits: compare to 1e-11 relative.
    EXPECT_NEAR(r.two_sided, k.two, 1e-11 + 1e-10 * k.two) << t;
    EXPECT_NEAR(r.less, k.less, 1e-11 + 1e-10 * k.less) << t;
    EXPECT_NEAR(r.greater, k.greater, 1e-11 + 1e-10 * k.greater) << t;
  }
}

TEST(Fisher, OneSidedSumsToOnePlusPointProbability) {
  // less + greater = 1 + P(A = a); for [[2, 3], [4, 1]]: P(A=2) = C(6,2)C(4,3)/C(10,5) = 60/252.
  const FisherResult r = fisherExact(2, 3, 4, 1);
  expectRel(r.less + r.greater, 1 + 60.0 / 252, "sum");
}

TEST(MannWhitney, UStatisticByHand) {
  // x = {0.5, 0.9, 1.4} against ten values: 0.5 beats 4, 0.9 beats 7, 1.4 beats all 10.
  const std::vector<double> x = {0.5, 0.9, 1.4};
  const std::vector<double> y = {0.1, 0.2, 0.3, 0.4, 0.6, 0.7, 0.8, 1.0, 1.1, 1.2};
  const MannWhitneyResult r = mannWhitneyU(x, y);
  EXPECT_DOUBLE_EQ(r.u, 21);
  EXPECT_TRUE(r.exact);
  // scipy.stats.mannwhitneyu(x, y, alternative=..., method='exact')
  expectRel(r.two_sided, 0.370629370629, "two-sided");
  expectRel(r.less, 0.856643356643, "less");
  expectRel(r.greater, 0.185314685315, "greater");
  // Ties count one half: {1, 2} vs {2}: 1 < 2, 2 = 2 -> U = 0.5.
  EXPECT_DOUBLE_EQ(mannWhitneyU({1, 2}, {2}).u, 0.5);
}

TEST(MannWhitney, ExactDistributionByHand) {
  // Sizes 2 and 2: the 6 orderings give U = 0, 1, 2, 2, 3, 4. x = {1, 2} below y = {3, 4}:
  // U = 0, P(U <= 0) = 1/6.
  const MannWhitneyResult r = mannWhitneyU({1, 2}, {3, 4});
  EXPECT_DOUBLE_EQ(r.u, 0);
  expectRel(r.less, 1.0 / 6, "less");
  expectRel(r.greater, 1.0, "greater");
  // U = 2 of {1, 4} vs {2, 3}: P(U <= 2) = 4/6, P(U >= 2) = 4/6.
  const MannWhitneyResult m = mannWhitneyU({1, 4}, {2, 3});
  EXPECT_DOUBLE_EQ(m.u, 2);
  expectRel(m.less, 4.0 / 6, "less");
  expectRel(m.greater, 4.0 / 6, "greater");
}

TEST(MannWhitney, ExactMatchesScipy) {
  const std::vector<double> x = {1.1, 2.3, 0.7, 4.5, 3.3}, y = {2.0, 5.1, 6.2, 3.9, 4.4, 7.0};
  const MannWhitneyResult r = mannWhitneyU(x, y);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 5);
  expectRel(r.two_sided, 0.0822510822511, "two-sided");
  expectRel(r.less, 0.0411255411255, "less");
  expectRel(r.greater, 0.974025974026, "greater");
}

TEST(MannWhitney, TiesUseTheCorrectedNormalApproximation) {
  // scipy.stats.mannwhitneyu(x, y, alternative=..., method='asymptotic', use_continuity=True)
  const std::vector<double> x = {1, 2, 2, 3, 3, 3, 4, 5, 5, 6};
  const std::vector<double> y = {3, 4, 4, 5, 5, 6, 6, 7, 8, 8, 9, 9};
  const MannWhitneyResult r = mannWhitneyU(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 17.5);
  expectRel(r.two_sided, 0.0052067079483, "two-sided");
  expectRel(r.less, 0.00260335397415, "less");
  expectRel(r.greater, 0.997885011067, "greater");
}

TEST(MannWhitney, LargeSamplesMatchScipy) {
  // 30 and 40 values (numpy default_rng(3) normals rounded to 6 digits), method='asymptotic'.
  const std::vector<double> x = {2.040919,  -2.555665, 0.418099,  -0.56777,  -0.452649, -0.215597,
                                 -2.019986, -0.231932, -0.865213, 3.323,     0.225787,  -0.352631,
                                 -0.281287, -0.668046, -1.055151, -0.390801, 0.481945,  -0.238554,
                                 0.957759,  -0.199802, 0.02426,   1.545821,  0.545106,  -0.505229,
                                 -0.182839, 0.540525,  1.935088,  -0.26962,  -0.243559, 1.002314};
  const std::vector<double> y = {
      -0.38646,  0.20828,   1.382539,  1.08035,   0.591517, 1.170104,  -2.328162, 1.521307,
      -0.459645, -1.16862,  0.776446,  1.200545,  0.055233, -0.576406, 0.526125,  0.447253,
      1.905598,  1.247408,  0.693816,  1.611633,  0.294477, -0.4259,   1.084058,  1.082538,
      0.285171,  -0.282809, 0.729154,  -1.993894, 1.190125, 0.991368,  -1.138857, 0.561354,
      -0.4641,   1.257221,  -1.534167, -0.414495, 1.20958,  1.656401,  -1.658005, 0.00196};
  const MannWhitneyResult r = mannWhitneyU(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 484);
  expectRel(r.two_sided, 0.170458261305, "two-sided");
  expectRel(r.less, 0.0852291306526, "less");
  expectRel(r.greater, 0.916606322378, "greater");
  // Swapping the samples mirrors U and the one-sided p-values.
  const MannWhitneyResult s = mannWhitneyU(y, x);
  EXPECT_DOUBLE_EQ(s.u, 30.0 * 40 - 484);
  expectRel(s.greater, r.less, "mirror");
}

TEST(MannWhitney, AllEqualGivesNoEvidence) {
  const MannWhitneyResult r =
      mannWhitneyU({1, 1, 1, 1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 1, 1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(r.u, 40.5);
  EXPECT_EQ(r.less, 1);
  EXPECT_EQ(r.greater, 1);
  EXPECT_EQ(r.two_sided, 1);
}

TEST(Holm, ByHand) {
  // Sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04 -> running max
  // 0.02, 0.03, 0.06, 0.06.
  const std::vector<double> adj = holmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  expectRel(adj[0], 0.03, "0.01");
  expectRel(adj[1], 0.06, "0.04");
  expectRel(adj[2], 0.06, "0.03");
  expectRel(adj[3], 0.02, "0.005");
  // Capped at 1; empty family.
  const std::vector<double> capped = holmAdjust({0.5, 0.6});
  EXPECT_EQ(capped[0], 1);
  EXPECT_EQ(capped[1], 1);
  EXPECT_TRUE(holmAdjust({}).empty());
}

TEST(Normal, Cdf) {
  expectRel(normalCdf(0), 0.5, "0");
  // Phi(1.959963984540054) = 0.975 (the z of a 95 % interval).
  EXPECT_NEAR(normalCdf(1.959963984540054), 0.975, 1e-12);
}

TEST(Binomial, McNemarByHand) {
  // 3 of 12 discordant pairs: P(X <= 3) = (C(12,0) + C(12,1) + C(12,2) + C(12,3)) / 2^12
  // = (1 + 12 + 66 + 220) / 4096 = 299 / 4096; P(X >= 3) = 1 - (1 + 12 + 66) / 4096.
  const BinomialResult r = binomialHalf(3, 12);
  expectRel(r.less, 299.0 / 4096, "less");
  expectRel(r.greater, 1 - 79.0 / 4096, "greater");
  expectRel(r.two_sided, 598.0 / 4096, "two-sided");
  // Every discordant pair one way: 10 of 10 has P = 2^-10.
  expectRel(binomialHalf(10, 10).greater, 1.0 / 1024, "10 of 10");
  expectRel(binomialHalf(10, 10).less, 1, "10 of 10 less");
  // No discordant pair: no evidence.
  const BinomialResult none = binomialHalf(0, 0);
  EXPECT_EQ(none.less, 1);
  EXPECT_EQ(none.greater, 1);
  EXPECT_EQ(none.two_sided, 1);
}

TEST(Binomial, MatchesScipy) {
  // scipy.stats.binomtest(k, n, 0.5, alternative=...).pvalue (SciPy 1.10.1).
  struct Case {
    long k, n;
    double greater, less, two;
  };
  const Case cases[] = {
      {42, 111, 0.9962075941122842, 0.006616803879413146, 0.013233607758826291},
      {69, 111, 0.006616803879413146, 0.9962075941122842, 0.013233607758826291},
      {20, 25, 0.0020386576652526855, 0.9995447397232056, 0.004077315330505371},
      {1, 1, 0.5, 1.0, 1.0},
      {500, 1000, 0.5126125090891801, 0.5126125090891801, 1.0},
      {510, 1000, 0.2739863729617383, 0.7466699786877735, 0.5479727459234766},
  };
  for (const auto& c : cases) {
    const BinomialResult r = binomialHalf(c.k, c.n);
    const std::string at = std::to_string(c.k) + " of " + std::to_string(c.n);
    expectRel(r.greater, c.greater, (at + " greater").c_str());
    expectRel(r.less, c.less, (at + " less").c_str());
    expectRel(r.two_sided, c.two, (at + " two-sided").c_str());
  }
}

TEST(Wilcoxon, TinySamplesByHand) {
  // d = x - y = {1, -2, 3}: ranks 1, 2, 3, W+ = 1 + 3 = 4. The 8 sign assignments give W+ = 0,
  // 1, 2, 3, 3 ({1, 2} and {3}), 4, 5, 6: P(W+ <= 4) = 6/8, P(W+ >= 4) = 3/8.
  const WilcoxonResult r = wilcoxonSignedRank({11, 8, 13}, {10, 10, 10});
  EXPECT_DOUBLE_EQ(r.w_plus, 4);
  EXPECT_EQ(r.n_nonzero, 3);
  EXPECT_EQ(r.n_zero, 0);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.less, 6.0 / 8);
  EXPECT_DOUBLE_EQ(r.greater, 3.0 / 8);
  EXPECT_DOUBLE_EQ(r.two_sided, 6.0 / 8);
  // One positive difference: W+ = 1, P(W+ >= 1) = 1/2, P(W+ <= 1) = 1.
  const WilcoxonResult one = wilcoxonSignedRank({2}, {1.5});
  EXPECT_DOUBLE_EQ(one.greater, 0.5);
  EXPECT_DOUBLE_EQ(one.less, 1);
  EXPECT_EQ(one.two_sided, 1);
  // Every one of 6 differences negative: W+ = 0, P = 2^-6; swapped, W+ = 21 and greater = 2^-6.
  const std::vector<double> lo = {1, 2, 3, 4, 5, 6}, hi = {1.5, 3, 4.5, 6, 7.5, 9};
  const WilcoxonResult neg = wilcoxonSignedRank(lo, hi), pos = wilcoxonSignedRank(hi, lo);
  EXPECT_DOUBLE_EQ(neg.w_plus, 0);
  EXPECT_DOUBLE_EQ(neg.less, 1.0 / 64);
  EXPECT_DOUBLE_EQ(neg.two_sided, 2.0 / 64);
  EXPECT_DOUBLE_EQ(pos.w_plus, 21);
  EXPECT_DOUBLE_EQ(pos.greater, 1.0 / 64);
  EXPECT_DOUBLE_EQ(pos.less, 1);
}

TEST(Wilcoxon, ExactMatchesEnumeration) {
  // Tie-free differences of n = 1..16 (|d| distinct, mixed signs: the sign of d_i from the bits
  // of a fixed pattern): the library's p-values against all 2^n sign assignments.
  for (int n = 1; n <= 16; ++n) {
    std::vector<double> x, y;
    double w = 0;
    for (int i = 0; i < n; ++i) {
      // |d| = 0.37 (i + 1) + 0.01 i², increasing in i, so rank i + 1; every third one negative.
      const double mag = 0.37 * (i + 1) + 0.01 * i * i;
      const bool negative = (i * 7 + n) % 3 == 0;
      x.push_back(5.0 + (negative ? -mag : mag));
      y.push_back(5.0);
      w += negative ? 0 : i + 1;
    }
    const WilcoxonResult r = wilcoxonSignedRank(x, y);
    const auto [le, ge] = enumerateSignedRank(n, w);
    const std::string at = "n = " + std::to_string(n);
    ASSERT_TRUE(r.exact) << at;
    EXPECT_DOUBLE_EQ(r.w_plus, w) << at;
    EXPECT_DOUBLE_EQ(r.less, le) << at;
    EXPECT_DOUBLE_EQ(r.greater, ge) << at;
    EXPECT_DOUBLE_EQ(r.two_sided, std::min(1.0, 2 * std::min(le, ge))) << at;
  }
}

TEST(Wilcoxon, KnownValues) {
  // R's ?wilcox.test example (Hollander & Wolfe 1973, p. 29, depression scale before and after
  // therapy): wilcox.test(x, y, paired = TRUE, alternative = "greater") gives V = 40, p-value =
  // 0.01953. By hand: W+ = 40 of 45, so W- = 5, and 10 of the 512 subsets of {1..9} sum to at
  // most 5 ({}, {1}..{5}, {1,2}, {1,3}, {1,4}, {2,3}): p = 10/512.
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const WilcoxonResult r = wilcoxonSignedRank(x, y);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 40);
  EXPECT_DOUBLE_EQ(r.greater, 10.0 / 512);
  // Darwin's Zea mays height differences (cross- minus self-fertilised, eighths of an inch; the
  // example of scipy.stats.wilcoxon's documentation): W+ = 96, W- = 10 + 14 = 24; 676 of the
  // 2^15 sign assignments have W- <= 24 (counted by enumerateSignedRank): greater = 676/32768 =
  // 0.0206298828125, two-sided 0.041259765625 (SciPy's documented values).
  const std::vector<double> d = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const WilcoxonResult z = wilcoxonSignedRank(d, std::vector<double>(d.size(), 0.0));
  EXPECT_TRUE(z.exact);
  EXPECT_DOUBLE_EQ(z.w_plus, 96);
  EXPECT_DOUBLE_EQ(z.greater, 676.0 / 32768);
  EXPECT_DOUBLE_EQ(z.two_sided, 0.041259765625);
  EXPECT_DOUBLE_EQ(enumerateSignedRank(15, 96).second, 676.0 / 32768);
}

TEST(Wilcoxon, ZerosAreDroppedAndUseTheNormalApproximation) {
  // d = {0, 0, 1, 2, -3, 4, 5}: the two zeros dropped (zero_method 'wilcox'), n = 5, W+ = 1 + 2
  // + 4 + 5 = 12; with zeros present the normal approximation (R and SciPy): mean 5·6/4 = 7.5,
  // variance 5·6·11/24 = 13.75, greater = Φ(−(12 − 7.5 − 0.5)/√13.75) = 0.14035633263 (Python's
  // math.erfc), less = Φ((12 − 7.5 + 0.5)/√13.75) = 0.91123507379.
  const WilcoxonResult r = wilcoxonSignedRank({3, 3, 4, 5, 0, 7, 8}, {3, 3, 3, 3, 3, 3, 3});
  EXPECT_EQ(r.n_zero, 2);
  EXPECT_EQ(r.n_nonzero, 5);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 12);
  expectRel(r.greater, 0.1403563326342479, "greater");
  expectRel(r.less, 0.9112350737939232, "less");
  expectRel(r.two_sided, 0.2807126652684958, "two-sided");
  // Every difference zero (identical runs): no evidence.
  const WilcoxonResult same = wilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(same.n_nonzero, 0);
  EXPECT_EQ(same.n_zero, 3);
  EXPECT_EQ(same.less, 1);
  EXPECT_EQ(same.greater, 1);
  EXPECT_EQ(same.two_sided, 1);
  const WilcoxonResult none = wilcoxonSignedRank({}, {});
  EXPECT_EQ(none.greater, 1);
}

TEST(Wilcoxon, TiesUseTheCorrectedNormalApproximation) {
  // d = {1, -1, 2, 2, 2, 3, -4, 5, 5, 6}: |d| ranks 1.5, 1.5, 4, 4, 4, 6, 7, 8.5, 8.5, 10, so
  // W+ = 1.5 + 3·4 + 6 + 2·8.5 + 10 = 46.5; n = 10, mean 27.5, variance 10·11·21/24 − ((2³ − 2)
  // + (3³ − 3) + (2³ − 2))/48 = 96.25 − 0.75 = 95.5; greater = Φ(−(46.5 − 27.5 − 0.5)/√95.5) =
  // 0.029173304093 (Python's math.erfc), less = Φ((46.5 − 27.5 + 0.5)/√95.5) = 0.977001104994.
  const std::vector<double> d = {1, -1, 2, 2, 2, 3, -4, 5, 5, 6};
  const WilcoxonResult r = wilcoxonSignedRank(d, std::vector<double>(d.size(), 0.0));
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 46.5);
  expectRel(r.greater, 0.029173304093212074, "greater");
  expectRel(r.less, 0.9770011049943068, "less");
  expectRel(r.two_sided, 0.05834660818642415, "two-sided");
  // Swapping x and y mirrors the one-sided p-values.
  const WilcoxonResult s = wilcoxonSignedRank(std::vector<double>(d.size(), 0.0), d);
  EXPECT_DOUBLE_EQ(s.w_plus, 55 - 46.5);
  expectRel(s.less, r.greater, "mirror");
}

TEST(Wilcoxon, ExactUpTo50Differences) {
  // 50 positive, distinct differences: exact, P(W+ >= 1275) = 2^-50 (one assignment of 2^50);
  // 51: the normal approximation (mean 51·52/4 = 663, variance 51·52·103/24 = 11381.5).
  std::vector<double> x, y;
  for (int i = 1; i <= 51; ++i) {
    x.push_back(i);
    y.push_back(0);
  }
  const WilcoxonResult big = wilcoxonSignedRank(x, y);
  EXPECT_FALSE(big.exact);
  const double want = normalCdf(-(1326 - 663 - 0.5) / std::sqrt(11381.5));  // about 2.6e-10
  EXPECT_NEAR(big.greater, want, 1e-12 * want);
  x.pop_back();
  y.pop_back();
  const WilcoxonResult r = wilcoxonSignedRank(x, y);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 1275);
  EXPECT_DOUBLE_EQ(r.greater, std::ldexp(1.0, -50));
  // One difference negative (rank 1): W+ = 1274, P(W+ >= 1274) = 2 · 2^-50.
  x[0] = -1;
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank(x, y).greater, std::ldexp(1.0, -49));
}
