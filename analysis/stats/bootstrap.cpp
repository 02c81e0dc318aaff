// The circular block bootstrap of the four moments (stats/intervals.hpp), resampled or in its
// large-sample limit.
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "stats/distributions.hpp"
#include "stats/intervals.hpp"

namespace millsim::stats {
namespace {

// Unbiased integer in [0, n) from the generator's raw output: std::uniform_int_distribution is
// implementation-defined, which would break "same seed, same interval" across standard libraries.
// r % n by a multiply instead of a 64-bit division: q = floor(r m / 2^64) with m = floor((2^64-1)/n)
// is q_true or q_true - 1 (r m / 2^64 > r/n - 1 since m > 2^64/n - 1 and r < 2^64), so one
// conditional subtraction gives r % n exactly.
class IndexDraw {
 public:
  explicit IndexDraw(std::size_t n)
      : n_(n),
        limit_(std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n),
        m_(std::numeric_limits<std::uint64_t>::max() / n) {}
  std::size_t operator()(std::mt19937_64& gen) const {
    std::uint64_t r;
    do r = gen();
    while (r >= limit_);
    const std::uint64_t q = static_cast<std::uint64_t>((static_cast<unsigned __int128>(r) * m_) >> 64);
    std::uint64_t rem = r - q * n_;
    if (rem >= n_) rem -= n_;
    return static_cast<std::size_t>(rem);
  }

 private:
  std::uint64_t n_, limit_, m_;
};

Interval percentile_interval(std::vector<double> v, double level) {
  // A resample can come out constant (short series, long blocks); its skewness is NaN and has no rank.
  v.erase(std::remove_if(v.begin(), v.end(), [](double d) { return !std::isfinite(d); }), v.end());
  if (v.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::sort(v.begin(), v.end());
  return {quantile_sorted(v, 0.5 * (1 - level)), quantile_sorted(v, 0.5 * (1 + level))};
}

// Power sums of (x - pivot)^k, k = 1..4, of every full block: sums[s] for the block of `block`
// samples starting at s (circular), from prefix sums, so a replicate costs one read per block
// whatever its length (the reads are random: one cache line each, not two). The pivot (the series'
// mean) keeps the prefixes' cancellation to the few digits n/block costs, against the energies'
// means far from zero.
struct Power {
  double s1, s2, s3, s4;
};

// The replicates read it at random: in 4 kB pages a 32 MB table (a million starts) misses the TLB
// on nearly every read, so it asks for transparent huge pages (a hint; where they are off it is
// an ordinary allocation).
struct HugePageFree {
  void operator()(Power* p) const { std::free(p); }
};
using PowerTable = std::unique_ptr<Power[], HugePageFree>;
PowerTable allocate_table(std::size_t count) {
  constexpr std::size_t kHuge = 2 << 20;
  const std::size_t bytes = (count * sizeof(Power) + kHuge - 1) / kHuge * kHuge;
  void* mem = std::aligned_alloc(kHuge, bytes);
  if (!mem) throw std::bad_alloc();
  madvise(mem, bytes, MADV_HUGEPAGE);
  return PowerTable(static_cast<Power*>(mem));
}

PowerTable block_sums(const std::vector<double>& x, double pivot, std::size_t block) {
  const std::size_t n = x.size();
  PowerTable p = allocate_table(n + block + 1);
  Power acc{0, 0, 0, 0};
  p[0] = acc;
  for (std::size_t i = 0; i < n + block; ++i) {
    const double d = x[i < n ? i : i - n] - pivot, d2 = d * d;
    acc.s1 += d;
    acc.s2 += d2;
    acc.s3 += d2 * d;
    acc.s4 += d2 * d2;
    p[i + 1] = acc;
  }
  // In place: sums[s] needs p[s] and p[s + block], neither yet overwritten.
  for (std::size_t s = 0; s < n; ++s)
    p[s] = {p[s + block].s1 - p[s].s1, p[s + block].s2 - p[s].s2, p[s + block].s3 - p[s].s3,
            p[s + block].s4 - p[s].s4};
  return p;
}

// The sums of a short block (the last of a resample, cut to n) from its samples.
void add_short_block(const std::vector<double>& x, double pivot, std::size_t start, std::size_t len, Power& s) {
  const std::size_t n = x.size();
  for (std::size_t j = 0; j < len; ++j) {
    const std::size_t i = start + j;
    const double d = x[i < n ? i : i - n] - pivot, d2 = d * d;
    s.s1 += d;
    s.s2 += d2;
    s.s3 += d2 * d;
    s.s4 += d2 * d2;
  }
}

// The moments of a resample from its power sums about the pivot (binomial expansion about the
// resample's own mean pivot + d), with the estimators of stats::moments. A resample whose variance
// is rounding (below 1e-12 of the series') is constant: NaN shape, as moments() gives.
Moments from_power_sums(const Power& s, std::size_t count, double pivot, double series_m2) {
  const double n = static_cast<double>(count), d = s.s1 / n;
  const double a2 = s.s2 / n, a3 = s.s3 / n, a4 = s.s4 / n;
  const double m2 = std::max(0.0, a2 - d * d);
  const double m3 = a3 - 3 * d * a2 + 2 * d * d * d;
  const double m4 = a4 - 4 * d * a3 + 6 * d * d * a2 - 3 * d * d * d * d;
  Moments m;
  m.n = count;
  m.mean = pivot + d;
  m.sd = std::sqrt(m2 * n / (n - 1));
  if (m2 > 1e-12 * series_m2) {
    m.skewness = m3 / std::pow(m2, 1.5);
    m.kurtosis = m4 / (m2 * m2);
  } else {
    m.sd = 0;
    m.skewness = m.kurtosis = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

// The moments of one resample straight from its samples, two passes in sample order as
// stats::moments: for resamples whose mean lies far from the pivot in units of their own spread
// (a few samples, long blocks), where the power sums' binomial expansion cancels.
Moments direct_moments(const std::vector<double>& x, const std::vector<std::size_t>& starts, std::size_t b) {
  const std::size_t n = x.size();
  const auto for_each = [&](auto f) {
    for (std::size_t q = 0; q < starts.size(); ++q)
      for (std::size_t j = 0, len = std::min(b, n - q * b); j < len; ++j) {
        const std::size_t i = starts[q] + j;
        f(x[i < n ? i : i - n]);
      }
  };
  double sum = 0;
  for_each([&](double v) { sum += v; });
  const double nn = static_cast<double>(n), mean = sum / nn;
  double s2 = 0, s3 = 0, s4 = 0;
  for_each([&](double v) {
    const double d = v - mean, d2 = d * d;
    s2 += d2;
    s3 += d2 * d;
    s4 += d2 * d2;
  });
  Moments m;
  m.n = n;
  m.mean = mean;
  m.sd = std::sqrt(s2 / (nn - 1));
  if (s2 > 0) {
    m.skewness = (s3 / nn) / std::pow(s2 / nn, 1.5);
    m.kurtosis = (s4 / nn) / ((s2 / nn) * (s2 / nn));
  } else {
    m.skewness = m.kurtosis = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

BootstrapResult resampled(const std::vector<double>& x, const Moments& whole, std::uint64_t seed, int replicates,
                          std::size_t b, double level) {
  const std::size_t n = x.size(), blocks = (n + b - 1) / b;
  const CentralMoments c = central_moments(x, whole.mean);
  const PowerTable sums = block_sums(x, whole.mean, b);
  const std::size_t last_len = n - (blocks - 1) * b;
  std::mt19937_64 gen(seed);
  const IndexDraw draw_index(n);
  std::vector<std::size_t> starts(blocks);
  std::vector<double> mean(replicates), sd(replicates), skew(replicates), kurt(replicates);
  for (int rep = 0; rep < replicates; ++rep) {
    Power s{0, 0, 0, 0};
    for (std::size_t q = 0; q + 1 < blocks; ++q) {
      const Power& block = sums[starts[q] = draw_index(gen)];
      s.s1 += block.s1;
      s.s2 += block.s2;
      s.s3 += block.s3;
      s.s4 += block.s4;
    }
    starts[blocks - 1] = draw_index(gen);
    if (last_len == b) {
      const Power& block = sums[starts[blocks - 1]];
      s.s1 += block.s1;
      s.s2 += block.s2;
      s.s3 += block.s3;
      s.s4 += block.s4;
    } else {
      add_short_block(x, whole.mean, starts[blocks - 1], last_len, s);
    }
    // The expansion loses about log10(d^2 / m2) digits, d the resample's mean offset from the
    // pivot: past a tenth of its sd (never, for a long series), take the samples themselves.
    const double d = s.s1 / static_cast<double>(n), m2 = s.s2 / static_cast<double>(n) - d * d;
    const Moments m = 100 * d * d < m2 ? from_power_sums(s, n, whole.mean, c.m2) : direct_moments(x, starts, b);
    mean[rep] = m.mean;
    sd[rep] = m.sd;
    skew[rep] = m.skewness;
    kurt[rep] = m.kurtosis;
  }
  BootstrapResult r;
  r.mean = percentile_interval(std::move(mean), level);
  r.sd = percentile_interval(std::move(sd), level);
  r.skewness = percentile_interval(std::move(skew), level);
  r.kurtosis = percentile_interval(std::move(kurt), level);
  return r;
}

// stat +- z sd*, sd*^2 = (n/b) Var_s(B_s) / n^2 over all n circular block starts s, B_s the sum of
// the influence values over the block at s. influence(d) takes d = x - mean.
template <class F>
Interval normal_limit(const std::vector<double>& x, double mean, double stat, std::size_t b, double z, F influence) {
  const std::size_t n = x.size();
  std::vector<double> prefix(n + b + 1, 0.0);
  for (std::size_t i = 0; i < n + b; ++i) prefix[i + 1] = prefix[i] + influence(x[i < n ? i : i - n] - mean);
  double sum = 0, sum2 = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const double block_sum = prefix[s + b] - prefix[s];
    sum += block_sum;
    sum2 += block_sum * block_sum;
  }
  const double nn = static_cast<double>(n), var_block = std::max(0.0, sum2 / nn - (sum / nn) * (sum / nn));
  const double sd_star = std::sqrt(nn / static_cast<double>(b) * var_block) / nn;
  return {stat - z * sd_star, stat + z * sd_star};
}

BootstrapResult large_sample_limit(const std::vector<double>& x, const Moments& whole, std::size_t b, double level) {
  const CentralMoments c = central_moments(x, whole.mean);
  const double z = normal_quantile(0.5 * (1 + level));
  BootstrapResult r;
  // Empirical influence functions (d = x - mean): of the mean, d; of m2, d^2 - m2; of m3,
  // d^3 - m3 - 3 m2 d; of m4, d^4 - m4 - 4 m3 d; sd, skewness and kurtosis by the chain rule.
  r.mean = normal_limit(x, whole.mean, whole.mean, b, z, [](double d) { return d; });
  if (!(c.m2 > 0)) {
    r.sd = {0, 0};
    r.skewness = r.kurtosis = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    return r;
  }
  const double m2 = c.m2, m3 = c.m3, m4 = c.m4, sd_pop = std::sqrt(m2);
  const double g1 = m3 / std::pow(m2, 1.5), g2 = m4 / (m2 * m2);
  // sd = sqrt(n/(n-1) m2): its influence is (n/(n-1))^(1/2) (d^2 - m2) / (2 sd_pop).
  const double sd_scale = std::sqrt(static_cast<double>(x.size()) / static_cast<double>(x.size() - 1));
  r.sd = normal_limit(x, whole.mean, whole.sd, b, z,
                      [&](double d) { return sd_scale * (d * d - m2) / (2 * sd_pop); });
  r.skewness = normal_limit(x, whole.mean, whole.skewness, b, z, [&](double d) {
    return (d * d * d - m3 - 3 * m2 * d) / std::pow(m2, 1.5) - 1.5 * g1 * (d * d - m2) / m2;
  });
  r.kurtosis = normal_limit(x, whole.mean, whole.kurtosis, b, z, [&](double d) {
    const double d2 = d * d;
    return (d2 * d2 - m4 - 4 * m3 * d) / (m2 * m2) - 2 * g2 * (d2 - m2) / m2;
  });
  return r;
}

}  // namespace

BootstrapResult block_bootstrap(const std::vector<double>& x, std::uint64_t seed, int replicates,
                                std::size_t block, double level, std::size_t max_blocks) {
  if (!(level > 0 && level < 1)) throw std::invalid_argument("stats::block_bootstrap level: p must lie in (0, 1)");
  if (replicates < 2) throw std::invalid_argument("stats::block_bootstrap: need at least 2 replicates");
  const Moments whole = moments(x);  // validates n >= 2 and finiteness
  const std::size_t n = whole.n;
  const std::size_t b = block == 0 ? automatic_block_length(x) : std::min(block, n);
  const std::size_t blocks = (n + b - 1) / b;
  BootstrapResult r = blocks > max_blocks ? large_sample_limit(x, whole, b, level)
                                          : resampled(x, whole, seed, replicates, b, level);
  r.block = b;
  r.blocks = blocks;
  r.resampled = blocks <= max_blocks;
  return r;
}

}  // namespace millsim::stats
