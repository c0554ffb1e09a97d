// The state store: linear probing at load at most 1/2, and an LSD radix sort for PRISM's state order.
#include "state_store.hpp"

#include <carepath/mdp/model.hpp>

#include <algorithm>
#include <numeric>

namespace carepath::mdp::prism::detail {

StateStore::StateStore(std::uint32_t words, std::uint64_t max_states, std::string model_name)
    : words_(words), max_states_(max_states), model_name_(std::move(model_name)) {
  grow();
}

void StateStore::grow() {
  // Four times larger each time: rehashing (random writes into a new table) costs a third of what doubling does.
  const std::size_t size = table_.empty() ? 256 : table_.size() * 4;
  std::vector<Entry> old = std::move(table_);
  table_.assign(size, Entry{});
  mask_ = size - 1;
  constexpr std::size_t kAhead = 8;
  for (std::size_t k = 0; k < old.size(); ++k) {
    if (k + kAhead < old.size() && old[k + kAhead].index != 0) prefetch(old[k + kAhead].key);
    const Entry& e = old[k];
    if (e.index == 0) continue;
    std::uint64_t slot = mix(e.key) & mask_;
    while (table_[slot].index != 0) slot = (slot + 1) & mask_;
    table_[slot] = e;
  }
}

std::uint32_t StateStore::intern(const std::uint64_t* words, std::uint64_t key) {
  std::uint64_t slot = mix(key) & mask_;
  for (;;) {
    const Entry& entry = table_[slot];
    if (entry.index == 0) break;
    if (entry.key == key) {
      if (words_ == 1) return entry.index - 1;
      const std::uint64_t* w = state(entry.index - 1);
      bool same = true;
      for (std::uint32_t k = 0; k < words_ && same; ++k) same = w[k] == words[k];
      if (same) return entry.index - 1;
    }
    slot = (slot + 1) & mask_;
  }
  if (count_ >= max_states_) {
    throw ModelError(model_name_ + ": the model has more than " + std::to_string(max_states_) +
                     " reachable states (the limit; raise it with --max-states N)");
  }
  if (count_ >= 0xFFFFFFF0u) throw ModelError(model_name_ + ": more than 2^32 states (carepath's indices are 32-bit)");
  const std::uint32_t index = count_++;
  packed_.insert(packed_.end(), words, words + words_);
  table_[slot] = Entry{key, index + 1};
  if (static_cast<std::uint64_t>(count_) * 2 > table_.size()) grow();
  return index;
}

std::vector<std::uint32_t> StateStore::sorted_order(const std::vector<std::uint32_t>& used_bits) const {
  const std::uint32_t n = count_;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 4096) {
    std::sort(order.begin(), order.end(), [this](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t* x = state(a);
      const std::uint64_t* y = state(b);
      for (std::uint32_t k = 0; k < words_; ++k) {
        if (x[k] != y[k]) return x[k] < y[k];
      }
      return false;
    });
    return order;
  }
  // LSD radix sort over the bits in use, 16 at a time, from the last word's lowest used bits to the first
  // word's highest.
  std::vector<std::uint32_t> scratch(n);
  std::vector<std::uint32_t> count(65537);
  std::vector<std::uint16_t> digit(n);
  for (std::uint32_t w = words_; w-- > 0;) {
    const std::uint32_t bits = used_bits[w];
    for (std::uint32_t low = 0; low < bits; low += 16) {
      const std::uint32_t shift = 64 - bits + low;
      const std::uint32_t width = std::min<std::uint32_t>(16, bits - low);
      const std::uint64_t mask = (std::uint64_t{1} << width) - 1;
      for (std::uint32_t i = 0; i < n; ++i)
        digit[i] = static_cast<std::uint16_t>((packed_[static_cast<std::size_t>(i) * words_ + w] >> shift) & mask);
      std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(mask + 2), 0u);
      for (std::uint32_t i = 0; i < n; ++i) ++count[static_cast<std::size_t>(digit[order[i]]) + 1];
      for (std::size_t k = 1; k <= mask + 1; ++k) count[k] += count[k - 1];
      for (std::uint32_t i = 0; i < n; ++i) scratch[count[digit[order[i]]]++] = order[i];
      order.swap(scratch);
    }
  }
  return order;
}

std::vector<std::uint64_t> StateStore::permuted(const std::vector<std::uint32_t>& order) const {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(order.size()) * words_);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::uint64_t* w = state(order[i]);
    for (std::uint32_t k = 0; k < words_; ++k) out[i * words_ + k] = w[k];
  }
  return out;
}

void StateStore::release_table() noexcept {
  table_ = {};
}

}  // namespace carepath::mdp::prism::detail
