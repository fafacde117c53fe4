#include "planning/set_cover.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/planning/random_instances.hpp"

namespace lookout::planning {
namespace {

TEST(SetCoverTest, PicksLargestFirstAndReportsUncovered) {
  // Element 6 is in no set.
  SetCoverInstance inst{7, {{0, 1}, {1, 2, 3, 4}, {4, 5}, {0, 5}}, 1};
  const SetCoverResult r = lazy_greedy_cover(inst);
  EXPECT_EQ(r.chosen, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(r.contributed[0], (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(r.contributed[1], (std::vector<std::uint32_t>{0, 5}));
  EXPECT_EQ(r.uncovered, (std::vector<std::uint32_t>{6}));
}

TEST(SetCoverTest, RequiredCoversKeepElementsUntilCoveredTwice) {
  SetCoverInstance inst{3, {{0, 1, 2}, {0, 1}, {2}, {1}}, 2};
  const SetCoverResult r = lazy_greedy_cover(inst);
  EXPECT_EQ(r.chosen, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(r.uncovered.empty());
  inst.sets = {{0, 1, 2}, {0}};
  // Elements 1 and 2 have one set each: they stay short of two covers.
  EXPECT_EQ(lazy_greedy_cover(inst).uncovered, (std::vector<std::uint32_t>{1, 2}));
}

TEST(SetCoverTest, LazyEqualsNaiveOnRandomInstances) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const int required = 1 + static_cast<int>(seed % 3);
    const auto inst = testing::random_instance(seed, 300, 120, 25, required);
    const SetCoverResult lazy = lazy_greedy_cover(inst);
    const SetCoverResult naive = naive_greedy_cover(inst);
    ASSERT_EQ(lazy.chosen, naive.chosen) << "seed " << seed;
    ASSERT_EQ(lazy.contributed, naive.contributed) << "seed " << seed;
    ASSERT_EQ(lazy.uncovered, naive.uncovered) << "seed " << seed;
  }
}

TEST(SetCoverTest, EveryChosenSetAddsSomethingAndCoverIsComplete) {
  const auto inst = testing::random_instance(99, 500, 200, 30, 1);
  const SetCoverResult r = lazy_greedy_cover(inst);
  std::vector<int> covers(inst.num_elements, 0);
  for (std::size_t k = 0; k < r.chosen.size(); ++k) {
    EXPECT_FALSE(r.contributed[k].empty());
    for (auto e : inst.sets[r.chosen[k]]) ++covers[e];
  }
  std::vector<int> coverable(inst.num_elements, 0);
  for (const auto& s : inst.sets)
    for (auto e : s) coverable[e] = 1;
  for (std::size_t e = 0; e < inst.num_elements; ++e) EXPECT_EQ(covers[e] > 0, coverable[e] == 1);
}

TEST(SetCoverTest, AccountMatchesGreedyBookkeeping) {
  const auto inst = testing::random_instance(5, 200, 80, 20, 1);
  const SetCoverResult greedy = lazy_greedy_cover(inst);
  const SetCoverResult again = account(inst, greedy.chosen);
  EXPECT_EQ(again.contributed, greedy.contributed);
  EXPECT_EQ(again.uncovered, greedy.uncovered);
}

TEST(SetCoverTest, PruningDropsTheGreedyTrapsMiddleSet) {
  // Greedy takes the big middle set first, then still needs both halves.
  SetCoverInstance inst{6, {{0, 1, 2}, {3, 4, 5}, {1, 2, 3, 4}}, 1};
  const SetCoverResult greedy = lazy_greedy_cover(inst);
  EXPECT_EQ(greedy.chosen, (std::vector<std::size_t>{2, 0, 1}));
  EXPECT_EQ(prune_redundant(inst, greedy).chosen, (std::vector<std::size_t>{0, 1}));
}

TEST(SetCoverTest, SwapsReplaceTwoSetsByOne) {
  // {0,1} and {2,3} were chosen; {0,1,2,3} alone does the job.
  SetCoverInstance inst{4, {{0, 1}, {2, 3}, {0, 1, 2, 3}}, 1};
  const SetCoverResult start = account(inst, {0, 1});
  EXPECT_EQ(prune_redundant(inst, start).chosen.size(), 2u);
  EXPECT_EQ(improve_by_swaps(inst, start).chosen, (std::vector<std::size_t>{2}));
}

TEST(SetCoverTest, ImprovementsNeverGrowNorUncover) {
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const auto inst = testing::random_instance(seed, 250, 100, 25, 1 + static_cast<int>(seed % 2));
    const SetCoverResult greedy = lazy_greedy_cover(inst);
    for (const SetCoverResult& better :
         {prune_redundant(inst, greedy), improve_by_swaps(inst, greedy)}) {
      EXPECT_LE(better.chosen.size(), greedy.chosen.size()) << seed;
      EXPECT_EQ(better.uncovered, greedy.uncovered) << seed;
    }
    EXPECT_LE(improve_by_swaps(inst, greedy).chosen.size(),
              prune_redundant(inst, greedy).chosen.size())
        << seed;
  }
}

TEST(SetCoverTest, BadInstancesAreRejected) {
  EXPECT_THROW(lazy_greedy_cover({2, {{0, 2}}, 1}), std::invalid_argument);
  EXPECT_THROW(lazy_greedy_cover({2, {{1, 1}}, 1}), std::invalid_argument);
  EXPECT_THROW(naive_greedy_cover({2, {{1}}, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::planning
