// The head's units: degrees and magnifications to VISCA positions and back, and the options'
// validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "drivers/ptz_visca/head_options.hpp"

namespace lookout::visca {
namespace {

// The message of validate()'s exception, empty when the options are valid.
std::string problem(const ViscaHeadOptions& o) {
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(ViscaHeadUnits, DefaultsMatchTheEviD70Table) {
  const ViscaHeadOptions o;
  ASSERT_EQ(problem(o), "");
  // EVI-D70: +10 degrees is 0085h (133 units, 9.975 degrees); VISCA pans right for positive
  // units, Lookout left, so Lookout's -10 is 0085h.
  EXPECT_EQ(pan_units(o, -10.0), 0x0085);
  EXPECT_EQ(pan_units(o, 170.0), static_cast<std::int16_t>(0xF725));  // -2267
  EXPECT_EQ(tilt_units(o, 90.0), 0x04B0);
  EXPECT_EQ(tilt_units(o, -30.0), static_cast<std::int16_t>(0xFE70));  // -400
}

TEST(ViscaHeadUnits, PositionsRoundTripIncludingNegativePan) {
  const ViscaHeadOptions o;
  for (double deg : {-170.0, -123.45, -0.075, 0.0, 0.3, 45.0, 169.9}) {
    const double back = pan_degrees(o, pan_units(o, deg));
    EXPECT_NEAR(back, deg, o.pan_deg_per_unit / 2.0 + 1e-9) << deg;
  }
  for (double deg : {-30.0, -7.5, 0.0, 12.34, 90.0}) {
    EXPECT_NEAR(tilt_degrees(o, tilt_units(o, deg)), deg, o.tilt_deg_per_unit / 2.0 + 1e-9) << deg;
  }
  EXPECT_DOUBLE_EQ(pan_degrees(o, -1), 0.075);
  EXPECT_DOUBLE_EQ(tilt_degrees(o, -1), -0.075);
}

TEST(ViscaHeadUnits, CommandsAreClampedToTheLimits) {
  ViscaHeadOptions o;
  o.pan_min_deg = -100.0;
  o.pan_max_deg = 60.0;
  o.tilt_min_deg = -20.0;
  o.tilt_max_deg = 45.0;
  o.invert_tilt = true;
  ASSERT_EQ(problem(o), "");
  EXPECT_DOUBLE_EQ(pan_degrees(o, pan_units(o, 200.0)), 60.0);
  // -100 and -20 are not whole units (-1333.3, -266.7): clamped to the units nearest them.
  EXPECT_DOUBLE_EQ(pan_degrees(o, pan_units(o, -200.0)), -1333 * 0.075);
  EXPECT_DOUBLE_EQ(tilt_degrees(o, tilt_units(o, 80.0)), 45.0);
  EXPECT_EQ(tilt_units(o, 45.0), -600);  // image flip: up is negative units
  EXPECT_DOUBLE_EQ(tilt_degrees(o, tilt_units(o, -90.0)), -267 * 0.075);
  EXPECT_DOUBLE_EQ(tilt_degrees(o, tilt_units(o, -19.99)), -267 * 0.075);
}

TEST(ViscaHeadZoom, TableIsInterpolatedBothWays) {
  ViscaHeadOptions o;
  o.zoom_table = {{0x0000, 1.0}, {0x1000, 2.0}, {0x3000, 10.0}, {0x4000, 18.0}};
  ASSERT_EQ(problem(o), "");
  EXPECT_DOUBLE_EQ(o.max_zoom(), 18.0);
  // Entries exactly, then halfway between entries.
  EXPECT_EQ(zoom_position(o, 1.0), 0x0000);
  EXPECT_EQ(zoom_position(o, 2.0), 0x1000);
  EXPECT_EQ(zoom_position(o, 18.0), 0x4000);
  EXPECT_EQ(zoom_position(o, 1.5), 0x0800);
  EXPECT_EQ(zoom_position(o, 6.0), 0x2000);
  EXPECT_DOUBLE_EQ(zoom_magnification(o, 0x0800), 1.5);
  EXPECT_DOUBLE_EQ(zoom_magnification(o, 0x2000), 6.0);
  EXPECT_DOUBLE_EQ(zoom_magnification(o, 0x3800), 14.0);
  // Clamped to 1..max_zoom and to the table's positions (the digital zoom range beyond 4000h).
  EXPECT_EQ(zoom_position(o, 0.5), 0x0000);
  EXPECT_EQ(zoom_position(o, 30.0), 0x4000);
  EXPECT_EQ(zoom_position(o, std::nan("")), 0x0000);
  EXPECT_DOUBLE_EQ(zoom_magnification(o, 0x7AC0), 18.0);
  for (std::uint16_t p = 0; p <= 0x4000; p += 0x0123) {
    EXPECT_NEAR(zoom_position(o, zoom_magnification(o, p)), p, 1.0) << p;
  }
}

TEST(ViscaHeadOptions, ValidationNamesTheKeyAndRange) {
  struct Case {
    void (*spoil)(ViscaHeadOptions&);
    const char* key;
    const char* range;
  };
  const Case cases[] = {
      {[](ViscaHeadOptions& o) { o.address = 8; }, "address", "1..7"},
      {[](ViscaHeadOptions& o) { o.pan_deg_per_unit = 0.0; }, "pan_deg_per_unit", "(0, 1]"},
      {[](ViscaHeadOptions& o) { o.tilt_deg_per_unit = NAN; }, "tilt_deg_per_unit", "(0, 1]"},
      {[](ViscaHeadOptions& o) { o.pan_deg_per_unit = 0.001; }, "pan_deg_per_unit", "32767"},
      {[](ViscaHeadOptions& o) { o.pan_max_deg = 200.0; }, "pan_max_deg", "(pan_min_deg, 180]"},
      {[](ViscaHeadOptions& o) { o.pan_min_deg = -190.0; }, "pan_min_deg", "[-180"},
      {[](ViscaHeadOptions& o) { o.tilt_max_deg = 95.0; }, "tilt_max_deg", "90]"},
      {[](ViscaHeadOptions& o) { o.tilt_min_deg = 91.0; }, "tilt_min_deg", "[-90"},
      {[](ViscaHeadOptions& o) { o.pan_speed = 0; }, "pan_speed", "1..24"},
      {[](ViscaHeadOptions& o) { o.tilt_speed = 0x18; }, "tilt_speed", "1..23"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0, 1.0}};
       },
       "zoom_table", "at least 2"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0x10, 1.0}, {0x4000, 18.0}};
       },
       "zoom_table[0].position", "0x0000"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0, 1.2}, {0x4000, 18.0}};
       },
       "zoom_table[0].magnification", "must be 1"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0, 1.0}, {0x4001, 18.0}};
       },
       "zoom_table[1].position", "0x4000"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0, 1.0}, {0x2000, 5.0}, {0x2000, 6.0}};
       },
       "zoom_table[2].position", "above the entry before"},
      {[](ViscaHeadOptions& o) {
         o.zoom_table = {{0, 1.0}, {0x2000, 5.0}, {0x4000, 4.0}};
       },
       "zoom_table[2].magnification", "above the entry before"},
  };
  for (const Case& c : cases) {
    ViscaHeadOptions o;
    c.spoil(o);
    const std::string message = problem(o);
    EXPECT_NE(message.find(std::string("option ") + c.key + " ="), std::string::npos)
        << c.key << ": " << message;
    EXPECT_NE(message.find(c.range), std::string::npos) << c.key << ": " << message;
  }
}

}  // namespace
}  // namespace lookout::visca
