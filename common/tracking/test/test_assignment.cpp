#include "dsaa/tracking/assignment.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace dsaa::tracking;

constexpr double kF = std::numeric_limits<double>::max();

TEST(Assignment, SquareOptimum) {
  // Classic example: greedy (row 0 -> col 0) would cost 1 + 5 + 6 = 12; optimum is 2 + 2 + 3 = 7
  // with row 0 -> col 1, row 1 -> col 0, row 2 -> col 2... checked by enumerating all 6.
  const std::vector<double> c = {1, 2, 9,
                                 2, 5, 8,
                                 7, 6, 3};
  const auto a = solve_assignment(c, 3, 3, kF);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));  // 2 + 2 + 3 = 7 (others: 9, 11, 18, 20, 22)
}

TEST(Assignment, RectangularAndForbidden) {
  // 2 tracks, 3 plots: track 0 may only take plot 2.
  const std::vector<double> c = {kF, kF, 4,
                                 1, 3, 2};
  EXPECT_EQ(solve_assignment(c, 2, 3, kF), (std::vector<int>{2, 0}));
  // 3 tracks, 1 plot: the cheapest takes it.
  EXPECT_EQ(solve_assignment({5, 1, 7}, 3, 1, kF), (std::vector<int>{-1, 0, -1}));
  // Maximises the number of pairs before the cost: {0->1, 1->0} (cost 20) beats {0->0} (cost 1).
  const std::vector<double> d = {1, 10,
                                 10, kF};
  EXPECT_EQ(solve_assignment(d, 2, 2, kF), (std::vector<int>{1, 0}));
  // Nothing allowed.
  EXPECT_EQ(solve_assignment({kF, kF}, 1, 2, kF), (std::vector<int>{-1}));
}

TEST(Gnn, IndependentClustersAndConflicts) {
  // Cluster A: tracks 0, 1 contend for plots 0, 1; cluster B: track 2 alone with plot 3;
  // track 3 has no gated plot.
  const std::vector<GatedPair> pairs = {{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.5}, {2, 3, 0.5}};
  const auto a = associate_gnn(pairs, 4, 4);
  // Options in A: {0->0, 1->?} leaves track 1 without plot 1 (not gated) -> 1 pair;
  // {0->1, 1->0} -> 2 pairs, cost 3.5: chosen.
  EXPECT_EQ(a, (std::vector<int>{1, 0, 3, -1}));
}
