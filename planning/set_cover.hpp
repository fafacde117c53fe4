// Set (multi)cover solvers behind the view planner (paper 2.1.4). Elements are (object, cell)
// pairs, sets are candidate views. The greedy solver repeatedly takes the set covering the most
// elements still short of `required` covers, until none is short or no set adds anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace lookout::planning {

struct SetCoverInstance {
  std::size_t num_elements = 0;
  // Each set lists distinct element ids below num_elements.
  std::vector<std::vector<std::uint32_t>> sets;
  // Covers each element needs before it stops counting (views per pair).
  int required = 1;
};

struct SetCoverResult {
  // Chosen sets, in the order they were chosen.
  std::vector<std::size_t> chosen;
  // For each chosen set, the elements it covered while they were still short of `required`.
  std::vector<std::vector<std::uint32_t>> contributed;
  // Elements covered fewer than `required` times in the end.
  std::vector<std::uint32_t> uncovered;
};

using SetCoverSolver = std::function<SetCoverResult(const SetCoverInstance&)>;

// Throws std::invalid_argument on an element id out of range, a repeated element in a set, or
// required < 1.
void validate(const SetCoverInstance& instance);

// Greedy with lazy evaluation: a max-heap of possibly stale gains; gains only shrink, so a popped
// set whose recomputed gain still tops the heap is the true maximum. Ties go to the lowest set
// index, which makes it choose exactly what naive_greedy_cover chooses.
SetCoverResult lazy_greedy_cover(const SetCoverInstance& instance);

// Reference greedy that recounts every set's gain at every step (for tests and benchmarks).
SetCoverResult naive_greedy_cover(const SetCoverInstance& instance);

// Local search on a cover: tries adding each unchosen set and pruning what it makes redundant;
// keeps the change when the cover shrinks, until no single addition helps. Never uncovers an
// element.
SetCoverResult improve_by_swaps(const SetCoverInstance& instance, const SetCoverResult& result);

// Drops chosen sets whose every element stays covered `required` times without them, latest
// chosen (smallest greedy gain) first, and recomputes the bookkeeping. Never adds a set and never
// uncovers an element, so it can only shrink a plan.
SetCoverResult prune_redundant(const SetCoverInstance& instance, const SetCoverResult& result);

// Given chosen sets in some order, fills `contributed` and `uncovered` as greedy would report
// them (used by exact solvers).
SetCoverResult account(const SetCoverInstance& instance, std::vector<std::size_t> chosen);

}  // namespace lookout::planning
