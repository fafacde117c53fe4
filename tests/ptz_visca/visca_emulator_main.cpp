// visca_emulator: a VISCA camera on a pseudo-terminal or on UDP loopback, for a split launch or a
// try by hand (docs: drivers/ptz_visca/components/visca_head.hpp).
//
//   visca_emulator --serial            prints the pty's path (give it to ViscaHead's `device`)
//   visca_emulator --udp PORT          VISCA over IP on 127.0.0.1:PORT (0: any; the port printed)
//   options: --pan-speed DEG_S  --tilt-speed DEG_S  --zoom-time S  --address N
// It runs until SIGINT or SIGTERM.
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "tests/ptz_visca/visca_emulator.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;

void on_signal(int) {
  g_stop = 1;
}

int usage(const std::string& problem) {
  std::cerr << "visca_emulator: " << problem
            << "\nusage: visca_emulator (--serial | --udp PORT) [--pan-speed DEG_S] "
               "[--tilt-speed DEG_S] [--zoom-time S] [--address N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  lookout::visca::testing::EmulatorOptions options;
  bool serial = false;
  long udp_port = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> double {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs " + what);
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0') {
        throw std::invalid_argument(a + ": '" + argv[i] + "' is not a number");
      }
      return v;
    };
    try {
      if (a == "--serial") {
        serial = true;
      } else if (a == "--udp") {
        udp_port = static_cast<long>(value("a port"));
      } else if (a == "--pan-speed") {
        options.pan_speed_deg_s = value("degrees a second");
      } else if (a == "--tilt-speed") {
        options.tilt_speed_deg_s = value("degrees a second");
      } else if (a == "--zoom-time") {
        options.zoom_full_range_s = value("seconds");
      } else if (a == "--address") {
        options.address = static_cast<int>(value("1..7"));
      } else {
        return usage("unknown argument '" + a + "'");
      }
    } catch (const std::invalid_argument& e) {
      return usage(e.what());
    }
  }
  if (serial == (udp_port >= 0)) return usage("give one of --serial and --udp PORT");
  if (udp_port > 65535) return usage("--udp: a port is 0..65535");
  if (!(options.pan_speed_deg_s > 0 && options.tilt_speed_deg_s > 0 &&
        options.zoom_full_range_s > 0) ||
      options.address < 1 || options.address > 7) {
    return usage("speeds and the zoom time are positive, the address 1..7");
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  try {
    lookout::visca::testing::ViscaEmulator camera(options);
    if (serial) {
      std::cout << camera.open_serial() << std::endl;
    } else {
      std::cout << camera.open_udp(static_cast<std::uint16_t>(udp_port)) << std::endl;
    }
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
