// The indices first, first + 1, ..., last - 1, for a range-for over a polygon's corners or spans.
// Written out rather than std::views::iota: clang 14 (the fuzz build's compiler) cannot
// compile libstdc++ 12's iota_view.
#pragma once
#include <cstddef>
#include <cstdint>

namespace pt {

struct IndexRange {
  uint32_t first = 0, last = 0;  // [first, last)
  struct Iterator {
    uint32_t i;
    uint32_t operator*() const { return i; }
    Iterator& operator++() { return ++i, *this; }
    bool operator!=(const Iterator& o) const { return i != o.i; }
  };
  Iterator begin() const { return {first}; }
  Iterator end() const { return {last}; }
  size_t size() const { return last - first; }
};

}  // namespace pt
