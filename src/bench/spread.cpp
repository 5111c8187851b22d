#include "bench/spread.h"

#include <algorithm>
#include <cstdio>

namespace pt {

Spread spread_of(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const size_t n = v.size(), trim = n >= 5 ? 1 : 0;
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v[trim], v[n - 1 - trim]};
}

Spread scaled(const Spread& s, double k) { return {s.median * k, s.low * k, s.high * k}; }

std::string range_text(const Spread& s, double scale, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.*f-%.*f)", decimals, s.low * scale, decimals,
                s.high * scale);
  return text;
}

std::vector<bool> pareto_front(const std::vector<Spread>& time, const std::vector<double>& error) {
  std::vector<bool> front(time.size());
  for (size_t a = 0; a < time.size(); ++a) {
    bool beaten = false;
    for (size_t b = 0; b < time.size() && !beaten; ++b) {
      const bool faster = time[b].faster_than(time[a]),
                 as_fast = faster || time[b].overlaps(time[a]);
      beaten = b != a && as_fast && error[b] <= error[a] && (faster || error[b] < error[a]);
    }
    front[a] = !beaten;
  }
  return front;
}

}  // namespace pt
