#pragma once
// An insert-only hash map for the compiler's memo tables: node address -> result in the
// graph walks, instruction -> slot in the tape builders. std::unordered_map allocates a node
// per insertion, and a compile of a large model makes millions of insertions; here the
// entries live in one vector in insertion order and an open-addressing table of indices
// (linear probing, power-of-two size, at most half full) finds them, so growing moves
// entries only as a vector does, and no value is ever default-constructed.
//
// Pointers returned by find() and insert() are valid until the next insert().

#include <algorithm>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace acausim {

template <class Key, class Value, class Hash = std::hash<Key>>
class FlatHashMap {
 public:
  explicit FlatHashMap(std::size_t expected = 0) { reserve(expected); }

  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }

  Value* find(const Key& key) {
    if (table_.empty()) return nullptr;
    for (std::size_t i = bucket(key);; i = (i + 1) & mask_) {
      const std::uint32_t slot = table_[i];
      if (slot == 0) return nullptr;
      if (entries_[slot - 1].first == key) return &entries_[slot - 1].second;
    }
  }
  const Value* find(const Key& key) const { return const_cast<FlatHashMap*>(this)->find(key); }
  bool contains(const Key& key) const { return find(key) != nullptr; }

  /// The value of `key`, inserted as `value` if absent; second: whether it was inserted.
  std::pair<Value*, bool> insert(const Key& key, Value value) {
    if (2 * (entries_.size() + 1) > table_.size()) grow(std::max<std::size_t>(16, 2 * table_.size()));
    for (std::size_t i = bucket(key);; i = (i + 1) & mask_) {
      const std::uint32_t slot = table_[i];
      if (slot == 0) {
        entries_.emplace_back(key, std::move(value));
        table_[i] = static_cast<std::uint32_t>(entries_.size());
        return {&entries_.back().second, true};
      }
      if (entries_[slot - 1].first == key) return {&entries_[slot - 1].second, false};
    }
  }

  /// Empties the map but keeps its memory, for a walk that runs once per expression of a
  /// system. Zeroing the table costs its size; that is paid for by the previous use if it
  /// filled at least an eighth of it, and otherwise the table is dropped (the next insert
  /// starts small), so one large expression does not make every later clear() large.
  void clear() {
    const std::size_t used = entries_.size();
    entries_.clear();
    if (table_.size() > 8 * std::max<std::size_t>(used, 8)) {
      table_.clear();
      mask_ = 0;
      shift_ = 64;
    } else {
      std::fill(table_.begin(), table_.end(), 0u);
    }
  }

  /// Makes room for `expected` entries without growing.
  void reserve(std::size_t expected) {
    if (expected == 0) return;
    std::size_t size = 16;
    while (size < 2 * expected) size *= 2;
    if (size > table_.size()) grow(size);
    entries_.reserve(expected);
  }

 private:
  std::size_t bucket(const Key& key) const {
    // Fibonacci hashing spreads the low-entropy bits of addresses and small integers.
    const std::uint64_t h = static_cast<std::uint64_t>(Hash{}(key)) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h >> shift_);
  }
  void grow(std::size_t size) {
    // the entries grow with the table (it holds at most size / 2), in one allocation per
    // doubling instead of the vector's own doublings from one entry up
    entries_.reserve(size / 2);
    table_.assign(size, 0);
    mask_ = size - 1;
    shift_ = 64;
    for (std::size_t s = size; s > 1; s >>= 1) --shift_;
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      std::size_t i = bucket(entries_[k].first);
      while (table_[i] != 0) i = (i + 1) & mask_;
      table_[i] = static_cast<std::uint32_t>(k + 1);
    }
  }

  std::vector<std::pair<Key, Value>> entries_;
  std::vector<std::uint32_t> table_;  // 0: empty, else 1 + index into entries_
  std::size_t mask_ = 0;
  int shift_ = 64;
};

/// Hash of a node address (the map's Fibonacci step does the mixing).
struct AddressHash {
  std::size_t operator()(const void* p) const { return reinterpret_cast<std::uintptr_t>(p) >> 4; }
};

}  // namespace acausim
