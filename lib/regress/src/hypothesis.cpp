// Fisher's exact test, the binomial (McNemar) test, the Mann-Whitney U test, the Wilcoxon
// signed-rank test and Holm's correction (hypothesis.h).
#include "rmpbench/regress/hypothesis.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

double logChoose(long n, long k) {
  return std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
         std::lgamma(static_cast<double>(n - k) + 1);
}

}  // namespace

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

FisherResult fisherExact(long a, long b, long c, long d) {
  RMPB_CHECK(a >= 0 && b >= 0 && c >= 0 && d >= 0);
  // A ~ hypergeometric: row 1 has r1 = a + b draws from N = a+b+c+d items, c1 = a + c marked.
  const long r1 = a + b, c1 = a + c, n = a + b + c + d;
  const long lo = std::max(0L, r1 + c1 - n), hi = std::min(r1, c1);
  const double log_denom = logChoose(n, r1);
  std::vector<double> prob(static_cast<size_t>(hi - lo + 1));
  for (long x = lo; x <= hi; ++x)
    prob[static_cast<size_t>(x - lo)] =
        std::exp(logChoose(c1, x) + logChoose(n - c1, r1 - x) - log_denom);
  FisherResult r;
  r.less = r.greater = r.two_sided = 0;
  const double p_obs = prob[static_cast<size_t>(a - lo)];
  for (long x = lo; x <= hi; ++x) {
    const double p = prob[static_cast<size_t>(x - lo)];
    if (x <= a) r.less += p;
    if (x >= a) r.greater += p;
    if (p <= p_obs * (1 + 1e-7)) r.two_sided += p;
  }
  r.less = std::min(1.0, r.less);
  r.greater = std::min(1.0, r.greater);
  r.two_sided = std::min(1.0, r.two_sided);
  return r;
}

BinomialResult binomialHalf(long k, long n) {
  RMPB_CHECK(n >= 0 && k >= 0 && k <= n);
  BinomialResult r;
  if (n == 0) return r;
  // P(X = x) = C(n, x) / 2^n from lgamma, summed from the small end of each tail.
  const double log_half_n = static_cast<double>(n) * std::log(0.5);
  auto pmf = [&](long x) { return std::exp(logChoose(n, x) + log_half_n); };
  double le = 0, ge = 0;
  for (long x = 0; x <= k; ++x) le += pmf(x);
  for (long x = n; x >= k; --x) ge += pmf(x);
  r.less = std::min(1.0, le);
  r.greater = std::min(1.0, ge);
  r.two_sided = std::min(1.0, 2 * std::min(r.less, r.greater));
  return r;
}

namespace {

/// One-sided and two-sided p of an exact rank statistic `stat` (an integer value) from `counts`
/// of its values 0, 1, ... over all `total` equally likely arrangements: less = P(S <= stat),
/// greater = P(S >= stat), two_sided = 2 min of them (each capped at 1). Mann-Whitney's U and the
/// signed-rank W+ alike.
template <class Result>
void exactTails(const std::vector<double>& counts, double total, double stat, Result& r) {
  const size_t v = static_cast<size_t>(std::llround(stat));
  double le = 0, ge = 0;
  for (size_t k = 0; k < counts.size(); ++k) {
    if (k <= v) le += counts[k];
    if (k >= v) ge += counts[k];
  }
  r.less = std::min(1.0, le / total);
  r.greater = std::min(1.0, ge / total);
  r.two_sided = std::min(1.0, 2 * std::min(r.less, r.greater));
}

/// Counts of U = 0..m·n over all C(m+n, m) orderings of two tie-free samples of sizes m and n:
/// the coefficients of the Gaussian binomial [m+n choose m]_q = Π_{i=1..m} (1-q^{n+i})/(1-q^i).
std::vector<double> uCounts(size_t m, size_t n) {
  std::vector<double> c(m * n + 1, 0.0);
  c[0] = 1;
  size_t deg = 0;
  for (size_t i = 1; i <= m; ++i) {
    // Multiply by (1 - q^{n+i}), then divide by (1 - q^i) (a running sum with stride i).
    const size_t s = n + i;
    deg += n;  // the degree grows by (n + i) - i
    const size_t top = std::min(deg + i, c.size() - 1);
    for (size_t k = top; k >= s; --k) c[k] -= c[k - s];
    // Exact division: the terms above `deg` come out as 0.
    for (size_t k = i; k <= top; ++k) c[k] += c[k - i];
  }
  return c;
}

}  // namespace

MannWhitneyResult mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  RMPB_CHECK(!x.empty() && !y.empty());
  const size_t nx = x.size(), ny = y.size(), n = nx + ny;
  std::vector<std::pair<double, int>> all;  // value, sample (0 = x)
  all.reserve(n);
  for (double v : x) all.push_back({v, 0});
  for (double v : y) all.push_back({v, 1});
  std::sort(all.begin(), all.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  double rank_x = 0, tie_term = 0;
  bool ties = false;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && all[j].first == all[i].first) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1..j
    for (size_t k = i; k < j; ++k)
      if (all[k].second == 0) rank_x += mid;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) ties = true;
    tie_term += t * t * t - t;
    i = j;
  }
  MannWhitneyResult r;
  const double dnx = static_cast<double>(nx), dny = static_cast<double>(ny);
  r.u = rank_x - dnx * (dnx + 1) / 2;
  if (!ties && std::min(nx, ny) <= 8) {
    r.exact = true;
    // The distribution of U is symmetric and depends only on the sizes.
    const std::vector<double> c = uCounts(std::min(nx, ny), std::max(nx, ny));
    exactTails(c, std::accumulate(c.begin(), c.end(), 0.0), r.u, r);
    return r;
  }
  const double dn = static_cast<double>(n);
  const double mean = dnx * dny / 2;
  const double var = dnx * dny / 12 * ((dn + 1) - tie_term / (dn * (dn - 1)));
  if (!(var > 0)) {  // every value equal: no evidence either way
    r.less = r.greater = r.two_sided = 1;
    return r;
  }
  const double sd = std::sqrt(var);
  r.less = normalCdf((r.u - mean + 0.5) / sd);
  r.greater = normalCdf(-(r.u - mean - 0.5) / sd);
  r.two_sided = std::min(1.0, 2 * normalCdf(-(std::fabs(r.u - mean) - 0.5) / sd));
  return r;
}

namespace {

/// Counts of W+ = 0..n(n+1)/2 over the 2^n sign assignments of the ranks 1..n: the coefficients
/// of Π_{i=1..n} (1 + q^i). Exact in doubles for n <= 50 (every count below 2^50).
std::vector<double> signedRankCounts(size_t n) {
  std::vector<double> c(n * (n + 1) / 2 + 1, 0.0);
  c[0] = 1;
  size_t top = 0;
  for (size_t i = 1; i <= n; ++i) {
    top += i;
    for (size_t k = top; k >= i; --k) c[k] += c[k - i];
  }
  return c;
}

}  // namespace

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  RMPB_CHECK(x.size() == y.size());
  WilcoxonResult r;
  std::vector<double> d;  // the nonzero differences
  for (size_t i = 0; i < x.size(); ++i) {
    const double v = x[i] - y[i];
    if (v == 0)
      ++r.n_zero;
    else
      d.push_back(v);
  }
  const size_t n = d.size();
  r.n_nonzero = static_cast<long>(n);
  if (n == 0) return r;  // no evidence either way
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  double tie_term = 0;
  bool ties = false;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && std::fabs(d[j]) == std::fabs(d[i])) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1..j
    for (size_t k = i; k < j; ++k)
      if (d[k] > 0) r.w_plus += mid;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) ties = true;
    tie_term += t * t * t - t;
    i = j;
  }
  if (!ties && r.n_zero == 0 && n <= 50) {
    r.exact = true;
    exactTails(signedRankCounts(n), std::ldexp(1.0, static_cast<int>(n)), r.w_plus, r);
    return r;
  }
  const double dn = static_cast<double>(n);
  const double mean = dn * (dn + 1) / 4;
  const double var = dn * (dn + 1) * (2 * dn + 1) / 24 - tie_term / 48;
  const double sd = std::sqrt(var);  // > 0: var >= n(n+1)(2n+1)/24 - (n³-n)/48 > 0 for n >= 1
  r.less = normalCdf((r.w_plus - mean + 0.5) / sd);
  r.greater = normalCdf(-(r.w_plus - mean - 0.5) / sd);
  r.two_sided = std::min(1.0, 2 * normalCdf(-(std::fabs(r.w_plus - mean) - 0.5) / sd));
  return r;
}

std::vector<double> holmAdjust(const std::vector<double>& p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) { return p[i] < p[j]; });
  std::vector<double> out(m);
  double running = 0;
  for (size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    out[order[k]] = running;
  }
  return out;
}

}  // namespace rmpbench
