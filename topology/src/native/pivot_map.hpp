// An open-addressing hash map from simplex keys to 32-bit values, for the
// pivots of the cohomology reduction: one flat table, no per-node
// allocation, which is where std::unordered_map spends most of its memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "../workspace.hpp"
#include "flag_complex.hpp"

namespace forcenet::topology::native {

template <int N>
class PivotMap {
public:
  using Key = SimplexKey<N>;

  // Value of `key`, or nullptr.
  const std::uint32_t* find(const Key& key) const noexcept {
    if (size_ == 0) return nullptr;
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i][0] == kEmpty) return nullptr;
      if (keys_[i] == key) return &values_[i];
    }
  }

  // Inserts a key that is not yet present.
  void insert(const Key& key, std::uint32_t value) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t i = slot(key);
    while (keys_[i][0] != kEmpty) i = (i + 1) & mask_;
    keys_[i] = key;
    values_[i] = value;
    ++size_;
  }

  std::size_t size() const noexcept { return size_; }
  std::size_t memory_bytes() const noexcept { return keys_.capacity() * (sizeof(Key) + sizeof(std::uint32_t)); }

private:
  // An edge rank is never the largest 32-bit value (the backend refuses
  // graphs that large), so it marks a free slot.
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  std::size_t slot(const Key& key) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (auto x : key) {
      h ^= x;
      h *= 0xbf58476d1ce4e5b9ull;
      h ^= h >> 29;
    }
    h *= 0x94d049bb133111ebull;
    h ^= h >> 32;
    return static_cast<std::size_t>(h) & mask_;
  }

  // The old table goes to a spare from the thread's pool and back there, so
  // a map that grows as large as the last call's reuses its memory.
  void grow() {
    detail::Pooled<Key> old_keys_pool;
    detail::Pooled<std::uint32_t> old_values_pool;
    std::vector<Key>& old_keys = *old_keys_pool;
    std::vector<std::uint32_t>& old_values = *old_values_pool;
    old_keys.swap(keys_);
    old_values.swap(values_);
    const std::size_t capacity = old_keys.empty() ? 1024 : 2 * old_keys.size();
    Key empty{};
    empty[0] = kEmpty;
    keys_.assign(capacity, empty);
    values_.assign(capacity, 0);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i][0] != kEmpty) insert(old_keys[i], old_values[i]);
  }

  detail::Pooled<Key> keys_pool_;
  detail::Pooled<std::uint32_t> values_pool_;
  std::vector<Key>& keys_ = *keys_pool_;
  std::vector<std::uint32_t>& values_ = *values_pool_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace forcenet::topology::native
