// Dense LU (Eigen PartialPivLU) up to kDenseLimit unknowns, KLU (SuiteSparse) above.
#include "linear.hpp"

#include <Eigen/Dense>
#include <klu.h>

#include <cmath>
#include <numeric>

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
  // Triplets -> CSC with duplicates summed.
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

bool solve_absorbing(AbsorbingSystem& s, LinearSystem& scratch, std::vector<double>& q) {
  const std::uint32_t n = s.size;
  if (n > kEliminationLimit) {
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
    for (std::uint32_t i = 0; i < k; ++i) {
      const double qik = q[std::size_t{i} * n + k];
      if (qik == 0.0) continue;
      const double f = qik / pivot;
      for (std::uint32_t j = 0; j < k; ++j) {
        const double qkj = q[std::size_t{k} * n + j];
        if (qkj != 0.0 && j != i) q[std::size_t{i} * n + j] += f * qkj;
      }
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

}  // namespace carepath::mdp::detail
