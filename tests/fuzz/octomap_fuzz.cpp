// An OctoMap file as the planner takes it (`octomap` parameter, `lookout plan --octomap`): read,
// then searched for the candidate object locations, as the OctoMap planner does first. The
// first byte picks the format (even: binary .bt, odd: full .ot); only OctoMapError naming the
// file may come out, and a small file must not make a large search.
#include <cstdint>

#include "planning/octomap_planner.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto file =
      lookout::fuzz::write_input(data[0] % 2 == 0 ? "map.bt" : "map.ot", data + 1, size - 1);
  std::unique_ptr<octomap::OcTree> tree;
  try {
    tree = lookout::planning::load_octomap(file);
  } catch (const lookout::planning::OctoMapError& e) {
    lookout::fuzz::expect_names(e.what(), file.string());
    return 0;
  }
  // Bounded by a 20 m square, as the planner bounds the search by its map.
  const lookout::planning::BoundingBox bounds{{-10.0, -10.0}, {10.0, 10.0}};
  try {
    (void)lookout::planning::support_locations(*tree, lookout::planning::PlannerOptions{}, 1.0,
                                               bounds);
  } catch (const lookout::planning::OctoMapError& e) {
    lookout::fuzz::expect_names(e.what(), "not a map to plan on");
  }
  return 0;
}
