// Internal: solves the linear systems (I - P) x = b of SCCs and policies — GTH elimination or dense LU
// (Eigen) for small ones, sparse LU (SuiteSparse KLU) above, block by block for a policy's chain. Not public.
#pragma once

#include "tarjan.hpp"

#include <cstdint>
#include <vector>

namespace carepath::mdp::detail {

inline constexpr std::uint32_t kEliminationLimit = 400;
/// The same limit for the blocks of solve_absorbing_by_blocks, which hands larger blocks to KLU: the dense
/// elimination's n^2 matrix and column scans were half of consensus_coin4_K2's Pmax with blocks of
/// 240-514 at 400 (0.050 s; 0.025 s at 96, 0.030 s at 128, 0.046 s at 64: small KLU calls cost more).
inline constexpr std::uint32_t kBlockEliminationLimit = 96;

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

}  // namespace carepath::mdp::detail
