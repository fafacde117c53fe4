// Rendering one 320x240 frame of office_room (noise, blur and lighting on) at 1x and 13x zoom.
#include "drivers/sim/camera.hpp"
#include "drivers/sim/world.hpp"

#include <benchmark/benchmark.h>

#include <numbers>

namespace {

using namespace lookout::sim;

const World& office() {
  static const World world =
      load_world(LOOKOUT_SOURCE_DIR "/launch_scripts/worlds/office_room.yaml");
  return world;
}

void BM_RenderOfficeRoom(benchmark::State& state) {
  const World& w = office();
  const CameraRenderer camera(w, w.camera);
  const NavNode* node = w.graph.find(6);
  const Pose2D robot{node->position.x(), node->position.y(), 0.0};
  // Looking at the table with its objects, the view the search takes most often.
  const PtzPose ptz{85.0 * std::numbers::pi / 180.0, -10.0 * std::numbers::pi / 180.0,
                    static_cast<double>(state.range(0))};
  std::uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(camera.render(robot, ptz, seed++));
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderOfficeRoom)->Arg(1)->Arg(13)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
