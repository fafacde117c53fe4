// Random set cover instances shaped like view planning ones (sets of neighbouring elements).
#pragma once

#include <algorithm>
#include <random>
#include <set>

#include "planning/set_cover.hpp"

namespace lookout::planning::testing {

inline SetCoverInstance random_instance(unsigned seed, std::size_t elements, std::size_t sets,
                                        std::size_t max_set, int required) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> centre(0, elements - 1), size(1, max_set);
  std::uniform_int_distribution<int> jitter(-static_cast<int>(max_set), static_cast<int>(max_set));
  SetCoverInstance inst;
  inst.num_elements = elements;
  inst.required = required;
  for (std::size_t s = 0; s < sets; ++s) {
    std::set<std::uint32_t> members;
    const std::size_t c = centre(rng), n = size(rng);
    for (std::size_t k = 0; k < n; ++k) {
      const long e = static_cast<long>(c) + jitter(rng);
      if (e >= 0 && e < static_cast<long>(elements)) members.insert(static_cast<std::uint32_t>(e));
    }
    inst.sets.emplace_back(members.begin(), members.end());
  }
  return inst;
}

}  // namespace lookout::planning::testing
