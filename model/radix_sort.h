#pragma once
/// @file
/// A stable sort of (code, value) pairs by their 64-bit codes, for the many keys of grids and
/// octrees.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace model {

/// Sorts `coded` by its first member, keeping the order of equal ones: an LSD radix sort in
/// 16-bit digits, skipping the digits every element shares (a scene's keys differ only in their
/// low levels).
template <class T>
void StableSortByCode(std::vector<T>* coded) {
  if (coded->size() < 4096) {  // not worth the digits' counts
    std::stable_sort(coded->begin(), coded->end(),
                     [](const T& a, const T& b) { return a.first < b.first; });
    return;
  }
  std::vector<T> buffer(coded->size());
  uint64_t all_or = 0, all_and = ~uint64_t{0};
  for (const T& c : *coded) all_or |= c.first, all_and &= c.first;
  std::vector<size_t> count(size_t{1} << 16);
  for (int shift = 0; shift < 64; shift += 16) {
    if ((((all_or ^ all_and) >> shift) & 0xffff) == 0) continue;  // one digit for all
    std::fill(count.begin(), count.end(), 0);
    for (const T& c : *coded) ++count[(c.first >> shift) & 0xffff];
    size_t at = 0;
    for (size_t& n : count) {
      const size_t here = n;
      n = at;
      at += here;
    }
    for (const T& c : *coded) buffer[count[(c.first >> shift) & 0xffff]++] = c;
    coded->swap(buffer);
  }
}

}  // namespace model
