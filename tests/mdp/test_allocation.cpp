// Repeated build-and-solve of same-size York-shaped models allocates nothing after the first round:
// global operator new is counted (this file is its own test program for that reason).
#include "../../bench/york_shape.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/solver.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/validation.hpp>

#include <gtest/gtest.h>

#include "../common/count_allocations.hpp"

using namespace carepath;

TEST(Allocation, RepeatedValidationOfSameSizeModelsAllocatesNothing) {
  mdp::ModelBuilder builder;
  mdp::Model model;
  mdp::Solver solver;
  mdp::Result result;
  mdp::BitSet target;
  mdp::SolverOptions options;
  options.measure_time = false;
  // Two different paths of the same length: the second round must reuse everything.
  const auto moves_a = bench::york_moves(20);
  auto moves_b = moves_a;
  std::swap(moves_b.front(), moves_b.back());
  auto round = [&](const std::vector<bench::MoveOutcome>& moves) {
    const mdp::StateIndex goal = bench::build_york_path(builder, model, moves);
    target.assign(model.state_count(), false);
    target.set(goal);
    solver.reachability(model, nullptr, target, mdp::Objective::kMaximize, options, result);
    return result.value;
  };
  round(moves_a);
  round(moves_b);  // warm-up: workspaces reach their size
  const std::size_t before = test::allocations();
  double sum = 0;
  for (int i = 0; i < 100; ++i) sum += round(i % 2 == 0 ? moves_a : moves_b);
  const std::size_t allocations = test::allocations() - before;
  EXPECT_EQ(allocations, 0u);
  // And the answers are right: the closed form prod Ps / (Ps + Pf).
  double expected = 1.0;
  for (const auto& m : moves_a) expected *= m.success / (m.success + m.fail);
  EXPECT_NEAR(sum / 100.0, expected, 1e-12);
}

TEST(Allocation, ValidatingPathsOnAHeatedMapAllocatesNothing) {
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  core::HeatOverlay heat(env);
  const std::vector<core::NodeId> human{15, 11, 8, 4, 6};
  planner::apply_heat(env, human, 15, planner::heat_options(planner::Profile::kPaper), heat);
  planner::Validator validator;
  const std::vector<core::NodeId> a{25, 24, 22, 21, 19, 18, 14, 17}, b{17, 14, 18, 19, 21, 22, 24, 25};
  (void)validator.validate(env, &heat, a);
  (void)validator.validate(env, &heat, b);
  const std::size_t before = test::allocations();
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) sum += validator.validate(env, &heat, i % 2 == 0 ? a : b).success_probability;
  EXPECT_EQ(test::allocations() - before, 0u);
  EXPECT_GT(sum, 0.0);
}
