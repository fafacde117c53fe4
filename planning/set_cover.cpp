#include "planning/set_cover.hpp"

#include <algorithm>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace lookout::planning {
namespace {

std::size_t gain(const std::vector<std::uint32_t>& set, const std::vector<int>& covers,
                 int required) {
  std::size_t g = 0;
  for (std::uint32_t e : set) g += covers[e] < required ? 1 : 0;
  return g;
}

void take(const SetCoverInstance& inst, std::size_t s, std::vector<int>& covers,
          SetCoverResult& result) {
  std::vector<std::uint32_t> added;
  for (std::uint32_t e : inst.sets[s]) {
    if (covers[e] < inst.required) added.push_back(e);
    ++covers[e];
  }
  result.chosen.push_back(s);
  result.contributed.push_back(std::move(added));
}

void finish(const SetCoverInstance& inst, const std::vector<int>& covers, SetCoverResult& result) {
  for (std::size_t e = 0; e < inst.num_elements; ++e)
    if (covers[e] < inst.required) result.uncovered.push_back(static_cast<std::uint32_t>(e));
}

}  // namespace

void validate(const SetCoverInstance& instance) {
  if (instance.required < 1)
    throw std::invalid_argument("set cover: required covers " + std::to_string(instance.required) +
                                " must be >= 1");
  std::vector<std::size_t> seen(instance.num_elements, instance.sets.size());
  for (std::size_t s = 0; s < instance.sets.size(); ++s) {
    for (std::uint32_t e : instance.sets[s]) {
      if (e >= instance.num_elements)
        throw std::invalid_argument("set cover: set " + std::to_string(s) + " has element " +
                                    std::to_string(e) +
                                    " >= " + std::to_string(instance.num_elements));
      if (seen[e] == s)
        throw std::invalid_argument("set cover: set " + std::to_string(s) + " repeats element " +
                                    std::to_string(e));
      seen[e] = s;
    }
  }
}

SetCoverResult lazy_greedy_cover(const SetCoverInstance& inst) {
  validate(inst);
  std::vector<int> covers(inst.num_elements, 0);
  SetCoverResult result;
  // Key: (gain, -index) so that equal gains pop the lowest index first.
  using Key = std::pair<std::size_t, std::ptrdiff_t>;
  std::priority_queue<Key> heap;
  for (std::size_t s = 0; s < inst.sets.size(); ++s)
    if (!inst.sets[s].empty()) heap.emplace(inst.sets[s].size(), -static_cast<std::ptrdiff_t>(s));
  while (!heap.empty()) {
    const auto [stale, neg_index] = heap.top();
    heap.pop();
    const auto s = static_cast<std::size_t>(-neg_index);
    const std::size_t g = gain(inst.sets[s], covers, inst.required);
    if (g == 0) continue;
    if (g < stale && !heap.empty() && Key{g, neg_index} < heap.top()) {
      heap.emplace(g, neg_index);
      continue;
    }
    take(inst, s, covers, result);
  }
  finish(inst, covers, result);
  return result;
}

SetCoverResult naive_greedy_cover(const SetCoverInstance& inst) {
  validate(inst);
  std::vector<int> covers(inst.num_elements, 0);
  std::vector<bool> used(inst.sets.size(), false);
  SetCoverResult result;
  for (;;) {
    std::size_t best = inst.sets.size(), best_gain = 0;
    for (std::size_t s = 0; s < inst.sets.size(); ++s) {
      if (used[s]) continue;
      const std::size_t g = gain(inst.sets[s], covers, inst.required);
      if (g > best_gain) {
        best_gain = g;
        best = s;
      }
    }
    if (best_gain == 0) break;
    used[best] = true;
    take(inst, best, covers, result);
  }
  finish(inst, covers, result);
  return result;
}

namespace {

// Removes, latest first, chosen sets whose elements all stay covered `required` times.
void prune_in_place(const SetCoverInstance& inst, std::vector<std::size_t>& chosen,
                    std::vector<int>& covers) {
  std::vector<std::size_t> kept;
  for (std::size_t k = chosen.size(); k-- > 0;) {
    const auto& set = inst.sets[chosen[k]];
    const bool redundant = std::all_of(set.begin(), set.end(),
                                       [&](std::uint32_t e) { return covers[e] > inst.required; });
    if (!redundant) {
      kept.push_back(chosen[k]);
      continue;
    }
    for (std::uint32_t e : set) --covers[e];
  }
  chosen.assign(kept.rbegin(), kept.rend());
}

}  // namespace

SetCoverResult improve_by_swaps(const SetCoverInstance& inst, const SetCoverResult& result) {
  validate(inst);
  std::vector<std::size_t> chosen = result.chosen;
  std::vector<int> covers(inst.num_elements, 0);
  for (std::size_t s : chosen)
    for (std::uint32_t e : inst.sets[s]) ++covers[e];
  prune_in_place(inst, chosen, covers);
  std::vector<bool> in(inst.sets.size(), false);
  for (std::size_t s : chosen) in[s] = true;
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t c = 0; c < inst.sets.size(); ++c) {
      if (in[c] || inst.sets[c].empty()) continue;
      std::vector<std::size_t> trial = chosen;
      std::vector<int> trial_covers = covers;
      // First in the list so it is the last pruning considers: it must push others out.
      trial.insert(trial.begin(), c);
      for (std::uint32_t e : inst.sets[c]) ++trial_covers[e];
      prune_in_place(inst, trial, trial_covers);
      if (trial.size() >= chosen.size()) continue;
      for (std::size_t s : chosen) in[s] = false;
      chosen = std::move(trial);
      covers = std::move(trial_covers);
      for (std::size_t s : chosen) in[s] = true;
      improved = true;
    }
  }
  return account(inst, std::move(chosen));
}

SetCoverResult prune_redundant(const SetCoverInstance& inst, const SetCoverResult& result) {
  validate(inst);
  std::vector<int> covers(inst.num_elements, 0);
  for (std::size_t s : result.chosen)
    for (std::uint32_t e : inst.sets[s]) ++covers[e];
  std::vector<bool> keep(result.chosen.size(), true);
  for (std::size_t k = result.chosen.size(); k-- > 0;) {
    const auto& set = inst.sets[result.chosen[k]];
    const bool redundant = std::all_of(set.begin(), set.end(),
                                       [&](std::uint32_t e) { return covers[e] > inst.required; });
    if (!redundant) continue;
    keep[k] = false;
    for (std::uint32_t e : set) --covers[e];
  }
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < result.chosen.size(); ++k)
    if (keep[k]) chosen.push_back(result.chosen[k]);
  return account(inst, std::move(chosen));
}

SetCoverResult account(const SetCoverInstance& inst, std::vector<std::size_t> chosen) {
  validate(inst);
  std::vector<int> covers(inst.num_elements, 0);
  SetCoverResult result;
  for (std::size_t s : chosen) {
    if (s >= inst.sets.size())
      throw std::invalid_argument("set cover: chosen set " + std::to_string(s) + " out of range");
    take(inst, s, covers, result);
  }
  finish(inst, covers, result);
  return result;
}

}  // namespace lookout::planning
