#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace plcbc {

/// An active set of the ScaledMpqp as a bitmask over its rows (the combinatorial explorer's
/// key): one set differs from its neighbours by one bit, and the explored sets are a hash set.
class ActiveSetBits {
 public:
  ActiveSetBits() = default;
  ActiveSetBits(int n_rows, const std::vector<int>& rows)
      : words_(static_cast<std::size_t>((n_rows + 63) / 64), 0) {
    for (int i : rows) set(i);
  }

  bool test(int i) const { return (words_[word(i)] >> bit(i)) & 1u; }
  void set(int i) { words_[word(i)] |= std::uint64_t{1} << bit(i); }
  void reset(int i) { words_[word(i)] &= ~(std::uint64_t{1} << bit(i)); }
  ActiveSetBits with(int i) const {
    ActiveSetBits b = *this;
    b.set(i);
    return b;
  }
  ActiveSetBits without(int i) const {
    ActiveSetBits b = *this;
    b.reset(i);
    return b;
  }

  int count() const {
    int c = 0;
    for (std::uint64_t w : words_) c += __builtin_popcountll(w);
    return c;
  }
  /// The rows in the set, ascending.
  std::vector<int> rows() const {
    std::vector<int> out;
    for (std::size_t k = 0; k < words_.size(); ++k) {
      for (std::uint64_t w = words_[k]; w; w &= w - 1) {
        out.push_back(static_cast<int>(64 * k) + __builtin_ctzll(w));
      }
    }
    return out;
  }

  /// The bitmask, 64 rows a word (a message between ranks); from_words is its inverse.
  const std::vector<std::uint64_t>& words() const { return words_; }
  static ActiveSetBits from_words(const std::uint64_t* first, std::size_t n) {
    ActiveSetBits b;
    b.words_.assign(first, first + n);
    return b;
  }

  bool operator==(const ActiveSetBits& o) const { return words_ == o.words_; }
  /// A fixed total order (word by word), for a canonical exploration order.
  bool operator<(const ActiveSetBits& o) const { return words_ < o.words_; }

  std::size_t hash() const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::uint64_t w : words_) {
      h ^= w + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 31));
  }

 private:
  static std::size_t word(int i) { return static_cast<std::size_t>(i) >> 6; }
  static unsigned bit(int i) { return static_cast<unsigned>(i) & 63u; }
  std::vector<std::uint64_t> words_;
};

struct ActiveSetBitsHash {
  std::size_t operator()(const ActiveSetBits& b) const { return b.hash(); }
};

}  // namespace plcbc
