// What recording costs per message, the work the Recorder component's thread does for each
// message it takes (the executors only queue a pointer): the CDR Cyclone serializes
// (bag::to_cdr) and the MCAP writer's append (copy into the chunk, the chunk's CRC, and the
// chunk written and flushed to a file when it reaches 4 MiB). Beside them, a copy of the
// image's bytes (the floor) and the CRC over them alone. Types and sizes are a search's: 320x240
// bgr8 camera frames and search status. docs/BENCHMARKS.md ("Recording") has the
// figures.
#include <benchmark/benchmark.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "components/runtime/context.hpp"
#include "msg/all_types.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

using namespace lookout;

namespace {

std::shared_ptr<runtime::Context> context() {
  static auto c = runtime::Context::create();
  return c;
}

template <class T>
const ddsi_sertype* sertype() {
  using TS = idl::TypeSupport<T>;
  return bag::sertype_of(context()->participant(), TS::descriptor(), TS::kRosName);
}

sensor_msgs::msg::Image camera_frame() {
  sensor_msgs::msg::Image m;
  m.header.frame_id = "camera";
  m.width = 320;
  m.height = 240;
  m.encoding = "bgr8";
  m.step = 960;
  m.data.resize(960 * 240);
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = static_cast<uint8_t>(i * 7);
  return m;
}

lookout_msgs::msg::SearchStatus status() {
  lookout_msgs::msg::SearchStatus m;
  m.request_id = 1;
  m.state = lookout_msgs::msg::SearchStatus::LOOKING;
  m.objects_left = {"book", "cup", "mug", "phone"};
  m.objects_found = {"box", "plant"};
  m.robot_time = 123.5;
  m.message = "room 1, node 4, view 12 of 40";
  return m;
}

std::string scratch_file() {
  return (std::filesystem::temp_directory_path() / "lookout_recorder_benchmark.mcap").string();
}

template <class T>
void serialize(benchmark::State& state, const T& m) {
  const ddsi_sertype* st = sertype<T>();
  std::vector<uint8_t> cdr;
  for (auto _ : state) {
    bag::to_cdr(st, m, cdr);
    benchmark::DoNotOptimize(cdr.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * cdr.size()));
}

// Serialized and appended to a recording, as the recorder's thread does for each message.
template <class T>
void record(benchmark::State& state, const T& m) {
  const ddsi_sertype* st = sertype<T>();
  const std::string file = scratch_file();
  std::vector<uint8_t> cdr;
  {
    mcap::Writer w(file, mcap::WriterOptions{"ros2", "bench", 4 << 20});
    const uint16_t schema = w.add_schema(idl::TypeSupport<T>::kRosName, "ros2msg", "");
    const uint16_t channel = w.add_channel(schema, "/topic", "cdr", {});
    uint64_t t = 1;
    for (auto _ : state) {
      bag::to_cdr(st, m, cdr);
      w.write(channel, t, t, cdr.data(), cdr.size());
      ++t;
    }
    w.close();
  }
  std::filesystem::remove(file);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * cdr.size()));
}

void BM_CopyImageBytes(benchmark::State& state) {
  const auto m = camera_frame();
  std::vector<uint8_t> out(m.data.size());
  for (auto _ : state) {
    std::memcpy(out.data(), m.data.data(), m.data.size());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * m.data.size()));
}
// The chunk's CRC over one image's bytes (the writer computes it as the chunk is written).
void BM_CrcImage(benchmark::State& state) {
  const auto m = camera_frame();
  for (auto _ : state) benchmark::DoNotOptimize(mcap::crc32(m.data.data(), m.data.size()));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * m.data.size()));
}
// The same CRC a byte at a time (one table lookup per byte), as mcap::crc32 computed it before
// it sliced by 8: the ratio of the two in one run says what slicing saved.
void BM_CrcImageBytewise(benchmark::State& state) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto m = camera_frame();
  for (auto _ : state) {
    uint32_t c = 0xFFFFFFFFu;
    for (uint8_t b : m.data) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
    benchmark::DoNotOptimize(c ^ 0xFFFFFFFFu);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * m.data.size()));
}
void BM_SerializeImage(benchmark::State& state) {
  serialize(state, camera_frame());
}
void BM_RecordImage(benchmark::State& state) {
  record(state, camera_frame());
}
void BM_SerializeStatus(benchmark::State& state) {
  serialize(state, status());
}
void BM_RecordStatus(benchmark::State& state) {
  record(state, status());
}

}  // namespace

BENCHMARK(BM_CopyImageBytes);
BENCHMARK(BM_CrcImage);
BENCHMARK(BM_CrcImageBytewise);
BENCHMARK(BM_SerializeImage);
BENCHMARK(BM_RecordImage);
BENCHMARK(BM_SerializeStatus);
BENCHMARK(BM_RecordStatus);
BENCHMARK_MAIN();
