// Dense LU (Eigen, extended precision) up to kDenseLimit unknowns, KLU (SuiteSparse) above; GTH elimination
// for absorbing chains, and their block-by-block solve.
#include "linear.hpp"

#include <klu.h>
#include <Eigen/Dense>

#include <cmath>
#include <numeric>
#include <ranges>

namespace carepath::mdp::detail {
namespace {
constexpr std::uint32_t kDenseLimit = 96;

// Small systems are solved in extended precision (x87 long double: 64-bit mantissa): the York models'
// retry loops make expected rewards of ~1e3 whose double-precision LU error alone would exceed 1e-12.
bool solve_dense(LinearSystem& s) {
  using Matrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const auto n = static_cast<Eigen::Index>(s.size);
  Matrix a = Matrix::Zero(n, n);
  for (std::size_t i = 0; i < s.values.size(); ++i) a(s.rows[i], s.cols[i]) += static_cast<long double>(s.values[i]);
  Vector b(n);
  for (Eigen::Index i = 0; i < n; ++i) b(i) = static_cast<long double>(s.rhs[static_cast<std::size_t>(i)]);
  Eigen::FullPivLU<Matrix> lu(a);
  if (!lu.isInvertible()) return false;
  const Vector x = lu.solve(b);
  for (Eigen::Index i = 0; i < n; ++i) s.rhs[static_cast<std::size_t>(i)] = static_cast<double>(x(i));
  return true;
}

bool solve_klu(LinearSystem& s) {
  const std::uint32_t n = s.size;
  // Triplets -> CSC, duplicates summed below.
  std::vector<int> ap(n + 1, 0);
  for (auto c : s.cols) ++ap[c + 1];
  std::partial_sum(ap.begin(), ap.end(), ap.begin());
  std::vector<int> ai(s.values.size());
  std::vector<double> ax(s.values.size());
  std::vector<int> cursor(ap.begin(), ap.end() - 1);
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const int at = cursor[s.cols[i]]++;
    ai[static_cast<std::size_t>(at)] = static_cast<int>(s.rows[i]);
    ax[static_cast<std::size_t>(at)] = s.values[i];
  }
  // KLU rejects a row index twice in a column (KLU_INVALID, which read as "singular"): sum them. They arise
  // where two transitions of a choice lead into one collapsed end component, or a caller's triplets repeat.
  std::vector<int>& where = cursor;  // per row: its entry in the current column, or below the column's start
  std::fill(where.begin(), where.end(), -1);
  int kept = 0;
  for (std::uint32_t j = 0; j < n; ++j) {
    const int column_start = kept;
    const int p_end = ap[j + 1];
    for (int p = ap[j]; p < p_end; ++p) {
      const auto row = static_cast<std::size_t>(ai[static_cast<std::size_t>(p)]);
      if (where[row] >= column_start) {
        ax[static_cast<std::size_t>(where[row])] += ax[static_cast<std::size_t>(p)];
      } else {
        where[row] = kept;
        ai[static_cast<std::size_t>(kept)] = static_cast<int>(row);
        ax[static_cast<std::size_t>(kept)] = ax[static_cast<std::size_t>(p)];
        ++kept;
      }
    }
    ap[j] = column_start;
  }
  ap[n] = kept;
  klu_common common;
  klu_defaults(&common);
  // No block triangular form: the systems come from one SCC each (or a policy's chain inside one), so the
  // permutation finds little, and its maximum transversal was a third of the time on consensus_coin4_K2.
  common.btf = 0;
  const bool reuse = s.row_order.size() == n && s.column_order.size() == n;
  klu_symbolic* symbolic = reuse ? klu_analyze_given(static_cast<int>(n), ap.data(), ai.data(), s.row_order.data(),
                                                     s.column_order.data(), &common)
                                 : klu_analyze(static_cast<int>(n), ap.data(), ai.data(), &common);
  if (symbolic == nullptr) return false;
  if (!reuse) {
    s.row_order.assign(symbolic->P, symbolic->P + n);
    s.column_order.assign(symbolic->Q, symbolic->Q + n);
  }
  klu_numeric* numeric = klu_factor(ap.data(), ai.data(), ax.data(), symbolic, &common);
  bool ok = numeric != nullptr && common.status == KLU_OK;
  if (ok) ok = klu_solve(symbolic, numeric, static_cast<int>(n), 1, s.rhs.data(), &common) != 0;
  if (numeric != nullptr) klu_free_numeric(&numeric, &common);
  klu_free_symbolic(&symbolic, &common);
  return ok;
}
}  // namespace

bool solve_linear(LinearSystem& system) {
  const bool ok = system.size <= kDenseLimit ? solve_dense(system) : solve_klu(system);
  if (!ok) return false;
  for (double v : system.rhs) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool solve_absorbing(AbsorbingSystem& s, LinearSystem& scratch, std::vector<double>& q,
                     std::uint32_t elimination_limit) {
  const std::uint32_t n = s.size;
  if (n > elimination_limit) {
    scratch.clear(n);
    std::vector<double> diagonal(s.exit);
    for (std::size_t k = 0; k < s.probability.size(); ++k) {
      diagonal[s.from[k]] += s.probability[k];
      scratch.add(s.from[k], s.to[k], -s.probability[k]);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      scratch.add(i, i, diagonal[i]);
      scratch.rhs[i] = s.rhs[i];
    }
    if (!solve_linear(scratch)) return false;
    s.rhs.assign(scratch.rhs.begin(), scratch.rhs.end());
    return true;
  }
  // Dense Q (row-major), exits e, right-hand side b. Eliminate the last unknown first.
  q.assign(std::size_t{n} * n, 0.0);
  for (std::size_t k = 0; k < s.probability.size(); ++k) q[std::size_t{s.from[k]} * n + s.to[k]] += s.probability[k];
  std::vector<double>& e = s.exit;
  std::vector<double>& b = s.rhs;
  std::vector<double> d(n, 0.0);
  for (std::uint32_t k = n; k-- > 0;) {
    // Outflow of k to the unknowns still present (0..k-1) plus its exit: the pivot, a sum of non-negatives.
    double pivot = e[k];
    for (std::uint32_t j = 0; j < k; ++j) pivot += q[std::size_t{k} * n + j];
    if (!(pivot > 0.0)) return false;
    d[k] = pivot;
    const double* __restrict row_k = q.data() + std::size_t{k} * n;
    for (std::uint32_t i = 0; i < k; ++i) {
      double* __restrict row_i = q.data() + std::size_t{i} * n;
      const double qik = row_i[k];
      if (qik == 0.0) continue;
      const double f = qik / pivot;
      // Every column j < k, without a test: adding f * 0 leaves an entry as it is, and the diagonal entry
      // (j == i, a return to i through k) is never read — the pivots, the eliminations and the back
      // substitution read entries off the diagonal only. So the loop vectorizes (leader_sync4_4's one SCC
      // of 134 states: the tested loop was most of its expected-rounds check).
      for (std::uint32_t j = 0; j < k; ++j) row_i[j] += f * row_k[j];
      // What returns to i through k is a self-loop (dropped); what leaves through k adds to i's exit.
      e[i] += f * e[k];
      b[i] += f * b[k];
    }
  }
  // Back substitution in elimination order: x_k = (b_k + sum_{j<k} Q_kj x_j) / d_k.
  for (std::uint32_t k = 0; k < n; ++k) {
    double acc = b[k];
    for (std::uint32_t j = 0; j < k; ++j) acc += q[std::size_t{k} * n + j] * b[j];
    b[k] = acc / d[k];
    if (!std::isfinite(b[k])) return false;
  }
  return true;
}

bool solve_absorbing_by_blocks(AbsorbingSystem& s, LinearSystem& scratch, std::vector<double>& dense, BlockScratch& w) {
  // Small systems are eliminated whole: the search would cost more than it saves, and the elimination's
  // order is what gets the York models' expected rewards (~2400) within 1e-12 of PRISM's rationals — a few
  // units in the last place that block order can miss.
  const std::uint32_t n = s.size;
  if (n <= kBlockEliminationLimit) return solve_absorbing(s, scratch, dense);
  // Q by source (a counting sort), then its SCCs.
  const std::size_t m = s.from.size();
  w.start.assign(std::size_t{n} + 1, 0);
  for (const std::uint32_t i : s.from) ++w.start[i + 1];
  std::partial_sum(w.start.begin(), w.start.end(), w.start.begin());
  w.cursor.assign(w.start.begin(), w.start.end() - 1);
  w.target.resize(m);
  w.probability.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t at = w.cursor[s.from[k]]++;
    w.target[at] = s.to[k];
    w.probability[at] = s.probability[k];
  }
  const std::uint32_t* start = w.start.data();
  tarjan(
      n, w.target.data(),
      [start](std::uint32_t v) {
        return std::pair{start[v], start[v + 1]};
      },
      [](std::uint32_t) { return true; }, AllNodes{n}, w.tarjan);
  if (w.tarjan.start.size() == 2) return solve_absorbing(s, scratch, dense, kBlockEliminationLimit);  // one block
  w.local.resize(n);
  const bool solved = solve_found_blocks(
      w.tarjan, w.target.data(), w.probability.data(),
      [start](std::uint32_t i) {
        return std::pair{start[i], start[i + 1]};
      },
      [&s](std::uint32_t i) { return s.exit[i]; }, s.rhs.data(), w.local.data(), w.block, scratch, dense, true);
  scratch.forget_ordering();
  return solved;
}

}  // namespace carepath::mdp::detail
