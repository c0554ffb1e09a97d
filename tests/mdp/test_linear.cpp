// The internal linear solves (mdp/src/linear.hpp): the block-by-block solve of an absorbing chain against a
// closed-form recurrence, against the whole-system elimination and KLU, and its singular cases.
#include "../../mdp/src/linear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace carepath::mdp::detail {
namespace {

struct Solvers {
  LinearSystem linear;
  std::vector<double> dense;
  BlockScratch blocks;
};

// A chain 0 -> 1 -> ... -> n-1 -> out: from i, on with probability 0.6, out with 0.1, and (every seventh
// state) back to i - 3 with 0.3, else out with another 0.3; reward 1 per step. Back moves make blocks of
// four, the rest stand alone.
AbsorbingSystem ladder(std::uint32_t n) {
  AbsorbingSystem s;
  s.clear(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    s.rhs[i] = 1.0;
    s.exit[i] = 0.1;
    if (i + 1 < n)
      s.add(i, i + 1, 0.6);
    else
      s.exit[i] += 0.6;
    if (i % 7 == 6 && i >= 3)
      s.add(i, i - 3, 0.3);
    else
      s.exit[i] += 0.3;
  }
  return s;
}

TEST(BlockSolve, AcyclicChainMatchesItsRecurrence) {
  // Without back moves: x_i = (1 + 0.6 x_{i+1}) / 1, from the last state down (long double).
  constexpr std::uint32_t n = 700;
  AbsorbingSystem s;
  s.clear(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    s.rhs[i] = 1.0;
    s.exit[i] = i + 1 < n ? 0.4 : 1.0;
    if (i + 1 < n) s.add(i, i + 1, 0.6);
  }
  std::vector<long double> expected(n);
  for (std::uint32_t i = n; i-- > 0;) expected[i] = 1.0L + (i + 1 < n ? 0.6L * expected[i + 1] : 0.0L);
  Solvers w;
  ASSERT_TRUE(solve_absorbing_by_blocks(s, w.linear, w.dense, w.blocks));
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_NEAR(s.rhs[i], static_cast<double>(expected[i]), 1e-14 * static_cast<double>(expected[i])) << i;
  }
  EXPECT_EQ(w.blocks.tarjan.start.size() - 1, n);  // every unknown alone
}

TEST(BlockSolve, AgreesWithTheWholeSystemOnBlocksAndSingles) {
  // 300 unknowns: the reference is the elimination of the whole; 1,500: KLU on the whole.
  for (const std::uint32_t n : {300u, 1500u}) {
    AbsorbingSystem by_blocks = ladder(n), whole = ladder(n);
    Solvers a, b;
    ASSERT_TRUE(solve_absorbing_by_blocks(by_blocks, a.linear, a.dense, a.blocks)) << n;
    ASSERT_TRUE(solve_absorbing(whole, b.linear, b.dense)) << n;
    for (std::uint32_t i = 0; i < n; ++i)
      EXPECT_NEAR(by_blocks.rhs[i], whole.rhs[i], 1e-12 * whole.rhs[i]) << n << " " << i;
    std::size_t multi = 0;
    for (std::size_t k = 0; k + 1 < a.blocks.tarjan.start.size(); ++k)
      multi += a.blocks.tarjan.start[k + 1] - a.blocks.tarjan.start[k] > 1;
    EXPECT_GT(multi, 10u) << n;  // both kinds of block were solved
  }
}

TEST(BlockSolve, RandomChainsAgreeWithTheWholeSystem) {
  // Mostly forward moves with some back moves (blocks of every size, up to the whole), exits everywhere,
  // and repeated (row, column) pairs (moves clamped at the last state), which KLU must see summed. The
  // reference: the elimination of the whole up to 400 unknowns (it sums repeats itself), KLU above.
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::uint32_t n = 150 + static_cast<std::uint32_t>(trial) * 60;
    const double back_rate = 0.02 * trial;
    AbsorbingSystem s;
    s.clear(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      s.rhs[i] = unit(rng);
      s.exit[i] = 0.05 + 0.2 * unit(rng);
      const std::uint32_t moves = 1 + static_cast<std::uint32_t>(unit(rng) * 3);
      for (std::uint32_t k = 0; k < moves; ++k) {
        const bool back = unit(rng) < back_rate && i > 0;
        const std::uint32_t span = 1 + static_cast<std::uint32_t>(unit(rng) * 40);
        const std::uint32_t t = back ? (i > span ? i - span : 0) : std::min(n - 1, i + span);
        if (t != i) s.add(i, t, 0.2 + unit(rng));
      }
    }
    AbsorbingSystem reference = s;
    Solvers a, b;
    ASSERT_TRUE(solve_absorbing_by_blocks(s, a.linear, a.dense, a.blocks)) << trial;
    ASSERT_TRUE(solve_absorbing(reference, b.linear, b.dense)) << trial;
    for (std::uint32_t i = 0; i < n; ++i) {
      EXPECT_NEAR(s.rhs[i], reference.rhs[i], 1e-10 * std::abs(reference.rhs[i]) + 1e-14) << trial << " " << i;
    }
  }
}

// Blocks KLU factorizes: one of 400 unknowns in its own order (above kBlockEliminationLimit, up to
// kBlockNaturalOrderLimit) and one of 900 in AMD's, each a cycle i -> i+1 with a way back to its start and
// chords, chained (the second block's exits lead into the first), against KLU on the whole system.
TEST(BlockSolve, KluBlocksInTheirOwnOrderAndInAmdsAgreeWithTheWhole) {
  static_assert(400 > kBlockEliminationLimit && 400 <= kBlockNaturalOrderLimit && 900 > kBlockNaturalOrderLimit);
  constexpr std::uint32_t kSmall = 400, kLarge = 900, n = kSmall + kLarge;
  AbsorbingSystem s;
  s.clear(n);
  constexpr std::uint32_t kOut = ~0u;  // exit_to: out of the system
  auto block = [&](std::uint32_t first, std::uint32_t size, std::uint32_t exit_to) {
    for (std::uint32_t l = 0; l < size; ++l) {
      const std::uint32_t i = first + l;
      s.rhs[i] = 1.0 + 0.001 * l;
      s.add(i, first + (l + 1) % size, 0.5);        // round the cycle
      s.add(i, first + (l * 37 + 11) % size, 0.2);  // a chord
      if (exit_to == kOut)
        s.exit[i] = 0.3;
      else
        s.add(i, exit_to + l % kSmall, 0.3);  // into the block solved first
    }
  };
  block(0, kSmall, kOut);
  block(kSmall, kLarge, 0);
  AbsorbingSystem reference = s;
  Solvers a, b;
  ASSERT_TRUE(solve_absorbing_by_blocks(s, a.linear, a.dense, a.blocks));
  ASSERT_EQ(a.blocks.tarjan.start.size(), 3u);  // the two blocks
  ASSERT_TRUE(solve_absorbing(reference, b.linear, b.dense));
  for (std::uint32_t i = 0; i < n; ++i) EXPECT_NEAR(s.rhs[i], reference.rhs[i], 1e-12 * reference.rhs[i]) << i;
}

TEST(BlockSolve, SaysSingularWhereSomeUnknownCannotLeave) {
  Solvers w;
  {
    // State 150 keeps its mass: no exit, no move.
    const AbsorbingSystem s = ladder(200);
    AbsorbingSystem stuck;
    stuck.clear(200);
    for (std::size_t k = 0; k < s.from.size(); ++k) {
      if (s.from[k] != 150) stuck.add(s.from[k], s.to[k], s.probability[k]);
    }
    for (std::uint32_t i = 0; i < 200; ++i) {
      stuck.exit[i] = i == 150 ? 0.0 : s.exit[i];
      stuck.rhs[i] = s.rhs[i];
    }
    EXPECT_FALSE(solve_absorbing_by_blocks(stuck, w.linear, w.dense, w.blocks));
  }
  {
    // States 100..103 pass mass round in a ring and never leave: a closed block.
    const AbsorbingSystem s = ladder(200);
    AbsorbingSystem closed;
    closed.clear(200);
    for (std::size_t k = 0; k < s.from.size(); ++k) {
      if (s.from[k] >= 100 && s.from[k] <= 103) continue;
      closed.add(s.from[k], s.to[k], s.probability[k]);
    }
    for (std::uint32_t i = 0; i < 200; ++i) {
      closed.exit[i] = i >= 100 && i <= 103 ? 0.0 : s.exit[i];
      closed.rhs[i] = s.rhs[i];
    }
    for (std::uint32_t i = 100; i <= 103; ++i) closed.add(i, i == 103 ? 100 : i + 1, 1.0);
    EXPECT_FALSE(solve_absorbing_by_blocks(closed, w.linear, w.dense, w.blocks));
  }
}

}  // namespace
}  // namespace carepath::mdp::detail
