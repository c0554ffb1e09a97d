// Internal: iterative Tarjan SCC decomposition (no recursion) over a CSR adjacency with a node filter.
// SCCs come out in reverse topological order: an SCC is emitted after every SCC it can reach.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace carepath::mdp::detail {

// One word per node, as in Pearce's space-efficient variant (Inf. Process. Lett. 116, 2016): unvisited,
// done (assigned to an SCC, or outside the domain), or — while the node is on the stack — its low-link.
// A node's own DFS index lives in its frame. One random read per edge instead of three (index, low,
// on-stack), which is what the decomposition of large models waits on.
struct TarjanScratch {
  static constexpr std::uint32_t kUnvisited = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kDone = kUnvisited - 1;
  std::vector<std::uint32_t> rindex;
  std::vector<std::uint32_t> stack;
  struct Frame {
    std::uint32_t node, next, end, index;  // end kept here: recomputing it per resume is a chain of dependent loads
  };
  std::vector<Frame> frames;
  std::vector<std::uint32_t> finished;  // nodes whose search has ended and whose SCC is still open, in that order
  // Output: SCC k holds nodes[start[k] .. start[k+1]), in the order their searches ended (its root last):
  // every successor within the SCC comes before a node except along the search's back edges. Gauss–Seidel
  // needs fewer sweeps in it than in the stack's order, the reverse of the order the nodes were found in
  // (zeroconf_N1000_K6's four properties: 155 against 215).
  std::vector<std::uint32_t> start, nodes;
};

/// nodes 0..n-1; edges of v: targets[offsets(v).first .. offsets(v).second); only nodes with in_domain
/// true are visited and followed. `roots` lists the nodes to start from (in order). `prefetch(w)` is
/// called for the next edge's target while the current one is handled, to start loading what
/// offsets(w) reads (on large models each newly discovered node is a chain of cache misses).
/// `emitted_before` SCCs of one node each are already at the front of t.nodes (t.nodes sized n, t.start
/// holding 0, 1, ..., emitted_before - 1): they stay there, and the SCCs found follow them. in_domain is read for
/// every node once, before the search, to set that node's word of t.rindex.
/// The roots 0, 1, ..., count - 1 in order (std::views::iota's job; clang 14 cannot compile iota_view with
/// GCC 12's library, and the fuzzing and ThreadSanitizer builds use clang).
struct AllNodes {
  std::uint32_t count;
  struct Iter {
    std::uint32_t v;
    std::uint32_t operator*() const { return v; }
    Iter& operator++() {
      ++v;
      return *this;
    }
    bool operator!=(const Iter& o) const { return v != o.v; }
  };
  [[nodiscard]] Iter begin() const { return {0}; }
  [[nodiscard]] Iter end() const { return {count}; }
};

template <class Offsets, class InDomain, class Roots, class Prefetch>
void tarjan(std::uint32_t n, const std::uint32_t* targets, Offsets&& offsets, InDomain&& in_domain, Roots&& roots,
            TarjanScratch& t, Prefetch&& prefetch, std::uint32_t emitted_before = 0) {
  constexpr std::uint32_t kUnvisited = TarjanScratch::kUnvisited;
  constexpr std::uint32_t kDone = TarjanScratch::kDone;
  t.rindex.resize(n);
  std::uint32_t* rindex = t.rindex.data();
  for (std::uint32_t v = 0; v < n; ++v) rindex[v] = in_domain(v) ? kUnvisited : kDone;
  t.stack.clear();
  t.frames.clear();
  // Room for the deepest search up front: growing by doubling would copy (and fault in) twice what the
  // search uses; reserved pages are touched only as deep as it goes.
  t.stack.reserve(n);
  t.frames.reserve(n);
  t.start.resize(emitted_before);
  t.finished.resize(n);
  t.nodes.resize(n);
  std::uint32_t* finished = t.finished.data();
  std::uint32_t* nodes = t.nodes.data();
  std::uint32_t finished_count = 0, emitted = emitted_before;
  std::uint32_t counter = 0;
  for (std::uint32_t root : roots) {
    if (rindex[root] != kUnvisited) continue;
    {
      const auto [first, last] = offsets(root);
      t.frames.push_back({root, first, last, counter});
    }
    rindex[root] = counter++;
    t.stack.push_back(root);
    while (!t.frames.empty()) {
      auto& f = t.frames.back();
      const std::uint32_t v = f.node;
      const std::uint32_t end = f.end;
      bool descended = false;
      while (f.next < end) {
        const std::uint32_t w = targets[f.next++];
        if (f.next < end) {
          const std::uint32_t ahead = targets[f.next];
          __builtin_prefetch(rindex + ahead);
          prefetch(ahead);
        }
        const std::uint32_t rw = rindex[w];
        if (rw == kUnvisited) {
          rindex[w] = counter;
          t.stack.push_back(w);
          const auto [first, last] = offsets(w);
          t.frames.push_back({w, first, last, counter});
          ++counter;
          descended = true;
          break;
        }
        if (rw < rindex[v]) rindex[v] = rw;  // on the stack (kDone is larger than any index)
      }
      if (descended) continue;
      const std::uint32_t low = rindex[v];
      finished[finished_count++] = v;
      if (low == f.index) {
        // The SCC is the stack down to v. The same nodes end `finished`: every node whose search ended
        // since v was found is v's descendant, in this SCC or in one already emitted.
        t.start.push_back(emitted);
        const std::uint32_t scc_end = finished_count;
        std::uint32_t w;
        do {
          w = t.stack.back();
          t.stack.pop_back();
          rindex[w] = kDone;
          --finished_count;
        } while (w != v);
        for (std::uint32_t i = finished_count; i < scc_end; ++i) nodes[emitted++] = finished[i];
      }
      t.frames.pop_back();
      if (!t.frames.empty()) {
        const std::uint32_t parent = t.frames.back().node;
        if (low < rindex[parent]) rindex[parent] = low;
      }
    }
  }
  t.start.push_back(emitted);
  t.nodes.resize(emitted);
}

template <class Offsets, class InDomain, class Roots>
void tarjan(std::uint32_t n, const std::uint32_t* targets, Offsets&& offsets, InDomain&& in_domain, Roots&& roots,
            TarjanScratch& t) {
  tarjan(n, targets, offsets, in_domain, roots, t, [](std::uint32_t) {});
}

}  // namespace carepath::mdp::detail
