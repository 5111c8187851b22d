// A figure measured several times: its median and its spread. The spread is the range of the
// runs without the fastest and the slowest one (when there are 5 runs or more): one run that
// another program slowed down, or that a lucky moment sped up, does not widen it, while the
// range still covers what changes from one run of a bench to the next (the runs' middle half,
// tighter, does not).
#pragma once
#include <string>
#include <vector>

namespace pt {

struct Spread {
  double median = 0, low = 0, high = 0;
  bool overlaps(const Spread& o) const { return low <= o.high && o.low <= high; }
  // Faster beyond the noise: the whole of its spread lies below the other's.
  bool faster_than(const Spread& o) const { return high < o.low; }
};
Spread spread_of(std::vector<double> samples);
Spread scaled(const Spread& s, double k);  // every figure times k (1e3: seconds as milliseconds)
// "(1.402-1.486)": the spread times `scale` (1e3: seconds as milliseconds).
std::string range_text(const Spread& s, double scale, int decimals = 3);

// Pareto: which of these (time, error) points no other beats. b beats a when b is as fast (their
// spreads meet) or faster, at most as wrong, and better in one of the two.
std::vector<bool> pareto_front(const std::vector<Spread>& time, const std::vector<double>& error);

}  // namespace pt
