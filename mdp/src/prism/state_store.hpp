// Internal: the reachable states, bit-packed in discovery order, with an open-addressing hash table from a
// state to its index (the packed word itself as key when a state fits one word, so a lookup touches one
// cache line), and PRISM's numbering: the states sorted by their packed words.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace carepath::mdp::prism::detail {

class StateStore {
 public:
  StateStore(std::uint32_t words, std::uint64_t max_states, std::string model_name);

  [[nodiscard]] std::uint32_t words() const noexcept { return words_; }
  [[nodiscard]] std::uint32_t size() const noexcept { return count_; }
  [[nodiscard]] const std::uint64_t* state(std::uint32_t index) const noexcept {
    return &packed_[static_cast<std::size_t>(index) * words_];
  }

  [[nodiscard]] std::uint64_t key_of(const std::uint64_t* words) const noexcept {
    if (words_ == 1) return words[0];
    std::uint64_t h = 0;
    for (std::uint32_t k = 0; k < words_; ++k) h = mix(h ^ words[k]);
    return h;
  }
  /// Starts fetching the table slot a later intern(…, key) reads first.
  void prefetch(std::uint64_t key) const noexcept { __builtin_prefetch(&table_[mix(key) & mask_]); }
  /// The index of the state, added at the end if new. Throws ModelError past max_states or 2^32 states.
  std::uint32_t intern(const std::uint64_t* words, std::uint64_t key);
  std::uint32_t intern(const std::uint64_t* words) { return intern(words, key_of(words)); }

  /// PRISM's order (State.compareTo: the variables' values lexicographically, which is the packed words'
  /// order): order[i] is the discovery index of the i-th state. `used_bits` per word, the highest ones.
  [[nodiscard]] std::vector<std::uint32_t> sorted_order(const std::vector<std::uint32_t>& used_bits) const;
  /// The packed states in the given order (for the built model's state space).
  [[nodiscard]] std::vector<std::uint64_t> permuted(const std::vector<std::uint32_t>& order) const;
  /// Frees the hash table once exploration is over.
  void release_table() noexcept;

  static std::uint64_t mix(std::uint64_t x) noexcept {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return x;
  }

 private:
  struct Entry {
    std::uint64_t key = 0;
    std::uint32_t index = 0;  ///< state + 1; 0: empty
  };
  void grow();

  std::uint32_t words_;
  std::uint64_t max_states_;
  std::string model_name_;
  std::vector<std::uint64_t> packed_;
  std::vector<Entry> table_;
  std::uint64_t mask_ = 0;
  std::uint32_t count_ = 0;
};

}  // namespace carepath::mdp::prism::detail
