#pragma once
// A flat open-addressing hash table from undirected edges to a time stamp. The transformation
// asks "is this a source edge, and until when is it protected?" and "is this a target edge?"
// for every candidate swap, so this lookup is on the hot path.

#include <cstdint>
#include <limits>
#include <vector>

namespace metamorph {

class EdgeTable {
 public:
  EdgeTable() : EdgeTable(16) {}
  explicit EdgeTable(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < expected * 2) cap <<= 1;
    keys_.assign(cap, kEmpty);
    values_.assign(cap, 0.0);
  }

  void set(int a, int b, double value) {
    if ((size_ + 1) * 2 > keys_.size()) grow();
    const std::uint64_t k = key(a, b);
    std::size_t slot = find_slot(k);
    if (keys_[slot] == kEmpty) {
      keys_[slot] = k;
      ++size_;
    }
    values_[slot] = value;
  }
  bool contains(int a, int b) const { return keys_[find_slot(key(a, b))] != kEmpty; }
  /// The stored value, or `fallback` when the edge is not in the table.
  double get(int a, int b, double fallback) const {
    const std::size_t slot = find_slot(key(a, b));
    return keys_[slot] == kEmpty ? fallback : values_[slot];
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::uint64_t key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
           static_cast<std::uint32_t>(b);
  }
  std::size_t find_slot(std::uint64_t k) const {
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> 17) & mask;
    while (keys_[slot] != kEmpty && keys_[slot] != k) slot = (slot + 1) & mask;
    return slot;
  }
  void grow() {
    std::vector<std::uint64_t> old_keys = std::move(keys_);
    std::vector<double> old_values = std::move(values_);
    keys_.assign(old_keys.size() * 2, kEmpty);
    values_.assign(old_keys.size() * 2, 0.0);
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i] != kEmpty) {
        const std::size_t slot = find_slot(old_keys[i]);
        keys_[slot] = old_keys[i];
        values_[slot] = old_values[i];
        ++size_;
      }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<double> values_;
  std::size_t size_ = 0;
};

}  // namespace metamorph
