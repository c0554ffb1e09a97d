// Internal: iterative Tarjan SCC decomposition (no recursion) over a CSR adjacency with a node filter.
// SCCs come out in reverse topological order: an SCC is emitted after every SCC it can reach.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace carepath::mdp::detail {

struct TarjanScratch {
  static constexpr std::uint32_t kUnvisited = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> index, low;
  std::vector<std::uint32_t> stack;
  std::vector<std::uint8_t> on_stack;
  struct Frame {
    std::uint32_t node, next, end;  // end kept here: recomputing it per resume is a chain of dependent loads
  };
  std::vector<Frame> frames;
  // Output: SCC k holds nodes[start[k] .. start[k+1]).
  std::vector<std::uint32_t> start, nodes;
};

/// nodes 0..n-1; edges of v: targets[offsets(v).first .. offsets(v).second); only nodes with in_domain
/// true are visited and followed. `roots` lists the nodes to start from (in order).
template <class Offsets, class InDomain, class Roots>
void tarjan(std::uint32_t n, const std::uint32_t* targets, Offsets&& offsets, InDomain&& in_domain, Roots&& roots,
            TarjanScratch& t) {
  t.index.assign(n, TarjanScratch::kUnvisited);
  t.low.resize(n);
  t.on_stack.assign(n, 0);
  t.stack.clear();
  t.frames.clear();
  t.start.clear();
  t.nodes.clear();
  std::uint32_t counter = 0;
  for (std::uint32_t root : roots) {
    if (t.index[root] != TarjanScratch::kUnvisited || !in_domain(root)) continue;
    {
      const auto [first, last] = offsets(root);
      t.frames.push_back({root, first, last});
    }
    t.index[root] = t.low[root] = counter++;
    t.stack.push_back(root);
    t.on_stack[root] = 1;
    while (!t.frames.empty()) {
      auto& f = t.frames.back();
      const std::uint32_t v = f.node;
      const std::uint32_t end = f.end;
      bool descended = false;
      while (f.next < end) {
        const std::uint32_t w = targets[f.next++];
        if (!in_domain(w)) continue;
        if (t.index[w] == TarjanScratch::kUnvisited) {
          t.index[w] = t.low[w] = counter++;
          t.stack.push_back(w);
          t.on_stack[w] = 1;
          const auto [first, last] = offsets(w);
          t.frames.push_back({w, first, last});
          descended = true;
          break;
        }
        if (t.on_stack[w] && t.index[w] < t.low[v]) t.low[v] = t.index[w];
      }
      if (descended) continue;
      if (t.low[v] == t.index[v]) {
        t.start.push_back(static_cast<std::uint32_t>(t.nodes.size()));
        std::uint32_t w;
        do {
          w = t.stack.back();
          t.stack.pop_back();
          t.on_stack[w] = 0;
          t.nodes.push_back(w);
        } while (w != v);
      }
      t.frames.pop_back();
      if (!t.frames.empty()) {
        const std::uint32_t parent = t.frames.back().node;
        if (t.low[v] < t.low[parent]) t.low[parent] = t.low[v];
      }
    }
  }
  t.start.push_back(static_cast<std::uint32_t>(t.nodes.size()));
}

}  // namespace carepath::mdp::detail
