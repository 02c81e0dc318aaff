// Entropy of an energy distribution (thesis section 5.2): the discrete entropy S_N/k (Eq. 5.4) of the
// N-bin histogram, computed for a series of ever finer bins, a quadratic fitted to S_N/k against the
// bin number N (Fig. 5-4), and the fit's maximum taken as the estimate of the continuous entropy S_c/k.
//
// The thesis's own caveat: "This maximal estimate is extrapolated from the data and will, at present,
// have a significant error. [...] To reduce the error, a larger data set must be collected, allowing
// for larger values of N."
//
// Why the error is structural, not only statistical: for a continuous variable S_N/k grows like
// h + ln(N / (hi - lo)) (h the differential entropy) while the bins are well populated, and is capped
// at ln(n) once every sample sits in its own bin. The curve bends over because the sample runs out, so
// where the quadratic peaks depends on n, on the bin range and on the N range fitted, not only on the
// mill. Eq. 5.6 is printed as S_c/k = -lim S_N/k; the minus sign cannot be meant (S_N >= 0 and the
// thesis uses the positive maximum), and the limit itself diverges: the quantity that converges is
// S_N/k + ln(bin width), reported alongside as `differential`. Compare maxima only between samples
// of equal size binned over the same range.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace millsim::stats {

// -sum P_i ln P_i of the histogram with `bins` equal bins over [min, max] of the sample (the maximum
// goes in the last bin). Throws std::invalid_argument for bins == 0, an empty or constant sample, or
// non-finite values.
double histogram_entropy(const std::vector<double>& x, std::size_t bins);
// Same over a fixed [lo, hi], so that lab and simulation share bins; every sample must lie inside.
double histogram_entropy(const std::vector<double>& x, std::size_t bins, double lo, double hi);

struct EntropyPoint {
  std::size_t bins = 0;
  double entropy = 0;       // S_N/k, Eq. 5.4
  double differential = 0;  // S_N/k + ln((hi - lo) / N): the histogram estimate of Eq. 5.5
};

struct EntropyFit {
  std::vector<EntropyPoint> curve;
  std::array<double, 3> coeffs{};  // least squares S_N/k = c0 + c1 N + c2 N^2
  double bins_at_max = 0;          // vertex N* = -c1 / (2 c2); NaN when c2 >= 0 (no maximum)
  double max_entropy = 0;          // fit at N*: the thesis's S_c/k estimate; NaN when no maximum
  bool extrapolated = false;       // N* lies outside the fitted bin numbers
  std::string note;                // the caveat above, with this fit's numbers
};

// The section 5.2 procedure for the given bin numbers (at least 3 distinct), over [min, max] of x or
// over a fixed [lo, hi].
EntropyFit entropy_vs_bins(const std::vector<double>& x, const std::vector<std::size_t>& bins);
EntropyFit entropy_vs_bins(const std::vector<double>& x, const std::vector<std::size_t>& bins, double lo, double hi);

// The differential entropy h = -integral p ln p (nats, in the units of x) from a histogram:
// -sum P_i ln(P_i / width) over equal bins of `width` from the sample's minimum, plus the
// Miller-Madow term (K - 1) / (2n), K the occupied bins, which removes the plug-in estimate's
// first-order bias. width <= 0 takes Freedman-Diaconis' 2 IQR n^(-1/3). Unlike the thesis's
// S_N maximum this converges as n grows, and two samples compare whatever their sizes
// (both in the same units). Throws std::invalid_argument for fewer than 2 or non-finite
// values, or a sample with no spread.
struct DifferentialEntropy {
  double h = 0;          // nats
  double width = 0;      // the bin width used
  std::size_t bins = 0;  // bins from min to max
};
DifferentialEntropy differential_entropy(const std::vector<double>& x, double width = 0);

// Least-squares y = c0 + c1 t + c2 t^2 (at least 3 distinct t).
std::array<double, 3> quadratic_fit(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace millsim::stats
