// Internal: solves the linear systems (I - P) x = b of SCCs and policies — GTH elimination or dense LU
// (Eigen) for small ones, sparse LU (SuiteSparse KLU) above, block by block for a policy's chain. Not public.
#pragma once

#include "tarjan.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace carepath::mdp::detail {

inline constexpr std::uint32_t kEliminationLimit = 400;
/// The same limit for the blocks of solve_absorbing_by_blocks, which hands larger blocks to KLU: the dense
/// elimination's n^2 matrix and column scans were half of consensus_coin4_K2's Pmax with blocks of
/// 240-514 at 400 (0.050 s; 0.025 s at 96, 0.030 s at 128, 0.046 s at 64: small KLU calls cost more).
inline constexpr std::uint32_t kBlockEliminationLimit = 96;
/// Policy iteration's evaluations by blocks (solve_absorbing_by_blocks) give blocks above
/// kBlockEliminationLimit and up to this many unknowns to KLU in their own order (the search's: each block's
/// unknowns in the order Tarjan's search finished them), without a fill-reducing ordering: on
/// consensus_coin4_K2's Pmax (one block of 110-514 unknowns a round, a new pattern each) AMD was 15% of the
/// solve and its fill saved less (0.0197 -> 0.016 s, docs/benchmarks.md). Larger blocks are ordered (AMD):
/// their own order filled more than AMD saved on consensus_coin2_K16's Pmin from 600 (0.0036 -> 0.0040 s at
/// 1024), and a block's LU could fill towards dense (at 600 unknowns, 2.9 MB and 72 million multiply-adds at
/// most). The greedy policy's evaluation (start_from_greedy_policy) keeps AMD: csma3_4's Pmin, 0.072 -> 0.080 s
/// in the blocks' own order.
inline constexpr std::uint32_t kBlockNaturalOrderLimit = 600;

/// A square system given as triplets of the matrix A = I - P (row, column, value), assembled by the caller.
struct LinearSystem {
  std::uint32_t size = 0;
  std::vector<std::uint32_t> rows, cols;
  std::vector<double> values;
  std::vector<double> rhs;  ///< b; overwritten by the solution
  /// KLU's fill-reducing ordering (AMD), computed by the first sparse solve after forget_ordering() and
  /// reused while the size stays the same: policy iteration solves one system per round whose pattern
  /// changes only where the policy does, so one ordering serves them all.
  std::vector<int> row_order, column_order;
  void forget_ordering() noexcept {
    row_order.clear();
    column_order.clear();
  }
  void clear(std::uint32_t n) {
    size = n;
    rows.clear();
    cols.clear();
    values.clear();
    rhs.assign(n, 0.0);
  }
  void add(std::uint32_t r, std::uint32_t c, double v) {
    rows.push_back(r);
    cols.push_back(c);
    values.push_back(v);
  }
};

/// Solves in place (rhs becomes x). Returns false if the matrix is singular.
bool solve_linear(LinearSystem& system);

/// x = Q x + b for a transient (absorbing) chain: Q holds the transitions between distinct unknowns,
/// exit[i] the probability mass leaving the system from i (self-loops dropped, so the diagonal of I - Q
/// is exit[i] + sum_j Q_ij). Solved by GTH-style state elimination (Grassmann, Taksar & Heyman 1985),
/// which only adds non-negative quantities and so keeps full relative accuracy even when exits are tiny;
/// above elimination_limit unknowns (kEliminationLimit unless told), by KLU on I - Q.
struct AbsorbingSystem {
  std::uint32_t size = 0;
  std::vector<std::uint32_t> from, to;
  std::vector<double> probability;
  std::vector<double> exit;
  std::vector<double> rhs;  ///< b; overwritten by the solution
  void clear(std::uint32_t n) {
    size = n;
    from.clear();
    to.clear();
    probability.clear();
    exit.assign(n, 0.0);
    rhs.assign(n, 0.0);
  }
  void add(std::uint32_t i, std::uint32_t j, double p) {
    from.push_back(i);
    to.push_back(j);
    probability.push_back(p);
  }
};

/// Returns false if the system is singular (some unknown cannot leave) or not finite.
bool solve_absorbing(AbsorbingSystem& system, LinearSystem& scratch, std::vector<double>& dense,
                     std::uint32_t elimination_limit = kEliminationLimit);

/// What solve_absorbing_by_blocks reuses between calls (nothing is allocated for same-size systems).
struct BlockScratch {
  std::vector<std::uint32_t> start, cursor;  ///< n + 1: the transitions grouped by source
  std::vector<std::uint32_t> target;
  std::vector<double> probability;
  std::vector<std::uint32_t> local;  ///< per unknown: its index inside its block, once that block is reached
  TarjanScratch tarjan;
  AbsorbingSystem block;
};

/// The same system solved block by block: the strongly connected blocks of Q in reverse topological order
/// (each after the blocks it reaches), an unknown alone in its block in closed form — x_i = (b_i + sum_j
/// Q_ij x_j) / (exit_i + sum_j Q_ij), the same non-negative sums the elimination forms — and a larger block
/// by solve_absorbing with the mass into solved blocks as its exit. A policy's chain inside an MDP's SCC is
/// mostly acyclic (leader_async6: 14,299 of 14,357 unknowns alone), where one sparse LU of the whole would
/// spend most of its time ordering. Same answer as solve_absorbing, up to rounding; systems of up to
/// kBlockEliminationLimit unknowns go to solve_absorbing whole.
bool solve_absorbing_by_blocks(AbsorbingSystem& system, LinearSystem& scratch, std::vector<double>& dense,
                               BlockScratch& blocks);
/// The step both block-by-block solves share, once the blocks are found (`found`, successors first, as
/// tarjan() gives them): x = Q x + rhs solved block by block into x, which holds each unknown's right-hand
/// side on entry. rows(i) is unknown i's range of `target` and `probability` (an entry for i itself is
/// skipped: a normalized row's padding), exit(i) its mass leaving the system. An unknown alone in its block
/// is (rhs + sum p x) / (exit + sum p) over solved unknowns; a larger block goes to solve_absorbing with the
/// mass into solved blocks as its exit. `local` (one word per unknown, any contents) maps an unknown to its
/// place in its block. `own_order`: blocks of up to kBlockNaturalOrderLimit unknowns are factorized in their
/// own order, not AMD's. False where an unknown cannot leave or a value is not finite.
template <class Rows, class Exit>
bool solve_found_blocks(const TarjanScratch& found, const std::uint32_t* target, const double* probability, Rows&& rows,
                        Exit&& exit, double* x, std::uint32_t* local, AbsorbingSystem& block, LinearSystem& scratch,
                        std::vector<double>& dense, bool own_order) {
  const std::size_t blocks = found.start.size() - 1;
  for (std::size_t k = 0; k < blocks; ++k) {
    const std::uint32_t* nodes = found.nodes.data() + found.start[k];
    const std::uint32_t size = found.start[k + 1] - found.start[k];
    if (size == 1) {
      const std::uint32_t i = nodes[0];
      double outflow = exit(i), acc = x[i];
      const auto [first, last] = rows(i);
      for (std::uint32_t j = first; j < last; ++j) {
        if (target[j] == i) continue;
        outflow += probability[j];
        acc += probability[j] * x[target[j]];
      }
      if (!(outflow > 0.0)) return false;
      x[i] = acc / outflow;
      if (!std::isfinite(x[i])) return false;
      continue;
    }
    for (std::uint32_t l = 0; l < size; ++l) local[nodes[l]] = l;
    block.clear(size);
    for (std::uint32_t l = 0; l < size; ++l) {
      const std::uint32_t i = nodes[l];
      double out = exit(i), acc = x[i];
      const auto [first, last] = rows(i);
      for (std::uint32_t j = first; j < last; ++j) {
        const std::uint32_t t = target[j];
        if (t == i) continue;
        if (local[t] < size && nodes[local[t]] == t) {  // inside the block (local may be stale elsewhere)
          block.add(l, local[t], probability[j]);
        } else {
          out += probability[j];
          acc += probability[j] * x[t];
        }
      }
      block.exit[l] = out;
      block.rhs[l] = acc;
    }
    // The ordering kept for policy iteration's rounds belongs to whole systems; a block's is AMD's, or its
    // own order (own_order, up to kBlockNaturalOrderLimit unknowns).
    scratch.forget_ordering();
    if (own_order && size <= kBlockNaturalOrderLimit) {
      scratch.row_order.resize(size);
      for (std::uint32_t l = 0; l < size; ++l) scratch.row_order[l] = static_cast<int>(l);
      scratch.column_order.assign(scratch.row_order.begin(), scratch.row_order.end());
    }
    if (!solve_absorbing(block, scratch, dense, kBlockEliminationLimit)) return false;
    for (std::uint32_t l = 0; l < size; ++l) x[nodes[l]] = block.rhs[l];
  }
  return true;
}

}  // namespace carepath::mdp::detail
