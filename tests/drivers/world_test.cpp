// World files: the shipped worlds load and validate, and every kind of error names the file,
// the line and the key.
#include "drivers/sim/world.hpp"
#include "drivers/sim/ground_truth.hpp"
#include "vision/objects_file.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using lookout::sim::load_world;
using lookout::sim::parse_world;
using lookout::sim::World;
using lookout::sim::WorldError;

namespace {

fs::path source_dir() {
  const char* dir = std::getenv("LOOKOUT_SOURCE_DIR");
  return dir ? fs::path(dir) : fs::path(".");
}

const std::string kTextures = "/usr/share/doc/opencv-doc/examples/data";

// A small valid world; tests replace one marked line to break it. Line numbers are 1-based.
std::string valid_world(const std::string& object_line =
                            "  - {name: box, texture: box.png, width: 0.2, height: 0.1, depth: "
                            "0.1, position: [2.0, 1.0, 0.0]}",
                        const std::string& extra = "") {
  return "name: tiny\n"  // 1
         "texture_dir: " +
         kTextures +
         "\n"                                       // 2
         "walls:\n"                                 // 3
         "  - {id: s, from: [0, 0], to: [4, 0]}\n"  // 4
         "  - {id: e, from: [4, 0], to: [4, 3]}\n"  // 5
         "  - {id: n, from: [4, 3], to: [0, 3]}\n"  // 6
         "  - {id: w, from: [0, 3], to: [0, 0]}\n"  // 7
         "nodes:\n"                                 // 8
         "  - {id: 1, position: [1, 1]}\n"          // 9
         "  - {id: 2, position: [3, 2]}\n"          // 10
         "edges: [[1, 2]]\n"                        // 11
         "objects:\n"                               // 12
         + object_line +
         "\n"                  // 13
         "start: {node: 1}\n"  // 14
         + extra;              // 15...
}

// Parses `text` expecting an error at `line` on `key`, with `fragment` in the message.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& fragment) {
  try {
    parse_world(text, "/tmp/bad_world.yaml");
    FAIL() << "no error; expected " << key << " at line " << line;
  } catch (const WorldError& e) {
    EXPECT_EQ(e.file(), "/tmp/bad_world.yaml") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(
        std::string(e.what()).find("/tmp/bad_world.yaml:" + std::to_string(line) + ": " + key),
        std::string::npos)
        << e.what();
  }
}

}  // namespace

TEST(WorldTest, ValidWorldParses) {
  const World w = parse_world(valid_world(), "/tmp/tiny.yaml");
  EXPECT_EQ(w.name, "tiny");
  ASSERT_EQ(w.walls.size(), 4u);
  ASSERT_EQ(w.graph.nodes.size(), 2u);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].texture.texture->width(), 324);  // box.png
  EXPECT_EQ(w.objects[0].texture.texture_path, kTextures + "/box.png");
  EXPECT_DOUBLE_EQ(w.camera.hfov_deg, 47.5);
  EXPECT_DOUBLE_EQ(w.camera.mount_height, 1.0);
  EXPECT_DOUBLE_EQ(w.laser.mount_height, 0.30);
  EXPECT_DOUBLE_EQ(w.ptz.zoom_max, 13.0);
  EXPECT_DOUBLE_EQ(w.base.speed, 0.5);
}

TEST(WorldTest, EveryShippedWorldLoadsAndValidates) {
  const fs::path dir = source_dir() / "launch_scripts" / "worlds";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW({
      const World w = load_world(entry.path());
      EXPECT_FALSE(w.walls.empty());
      EXPECT_FALSE(w.objects.empty());
    });
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(WorldTest, OfficeRoomIsLikeThePapersFigure1) {
  const World w = load_world(source_dir() / "launch_scripts/worlds/office_room.yaml");
  // Area of the wall rectangle and number of nodes as the issue asks (30-35 m2, about 8 nodes).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& wall : w.walls) {
    lo = lo.cwiseMin(wall.a).cwiseMin(wall.b);
    hi = hi.cwiseMax(wall.a).cwiseMax(wall.b);
  }
  const double area = (hi - lo).prod();
  EXPECT_GE(area, 30.0);
  EXPECT_LE(area, 35.0);
  EXPECT_GE(w.graph.nodes.size(), 7u);
  EXPECT_LE(w.graph.nodes.size(), 9u);
  for (const char* name : {"book", "rice", "mousepad", "cup", "robot", "trackball"}) {
    EXPECT_NE(w.find_object(name), nullptr) << name;
  }
  const auto* cup = w.find_object("cup");
  EXPECT_DOUBLE_EQ(cup->box.width, 0.10);
  EXPECT_DOUBLE_EQ(cup->box.height, 0.14);
  const auto* robot = w.find_object("robot");
  EXPECT_DOUBLE_EQ(robot->box.width, 0.55);
  EXPECT_DOUBLE_EQ(robot->box.height, 0.63);
  // Objects at floor, table and shelf heights.
  EXPECT_DOUBLE_EQ(robot->box.position.z(), 0.0);
  EXPECT_DOUBLE_EQ(w.find_object("rice")->box.position.z(), 0.75);
  EXPECT_DOUBLE_EQ(w.find_object("book")->box.position.z(), 1.1);
}

TEST(WorldTest, RelativeTexturePathsResolveAgainstTheWorldFile) {
  const fs::path dir = fs::temp_directory_path() / "lookout_world_test_rel";
  fs::create_directories(dir / "tex");
  fs::copy_file(kTextures + "/box.png", dir / "tex" / "carton.png",
                fs::copy_options::overwrite_existing);
  std::string text = valid_world(
      "  - {name: box, texture: tex/carton.png, width: 0.2, height: 0.1, depth: 0.1, "
      "position: [2.0, 1.0, 0.0]}");
  text.replace(text.find("texture_dir:"),
               text.find('\n', text.find("texture_dir:")) - text.find("texture_dir:"),
               "# no texture_dir");
  std::ofstream(dir / "w.yaml") << text;
  const World w = load_world(dir / "w.yaml");
  EXPECT_EQ(fs::path(w.objects[0].texture.texture_path), (dir / "tex" / "carton.png"));
  fs::remove_all(dir);
}

TEST(WorldTest, MissingTextureNamesFileLineKey) {
  expect_error(valid_world("  - {name: box, texture: nope.png, width: 0.2, height: 0.1, depth: "
                           "0.1, position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].texture", "does not exist");
}

TEST(WorldTest, NodeIdUsedTwice) {
  std::string text = valid_world();
  text.replace(text.find("{id: 2, position"), 6, "{id: 1");
  expect_error(text, 10, "nodes[1].id", "used twice");
}

TEST(WorldTest, ObjectInsideAWall) {
  expect_error(valid_world("  - {name: box, texture: box.png, width: 0.4, height: 0.1, depth: "
                           "0.1, position: [4.0, 1.0, 0.0]}"),
               13, "objects[0].position", "inside wall 'e'");
}

TEST(WorldTest, NegativeSize) {
  expect_error(valid_world("  - {name: box, texture: box.png, width: -0.2, height: 0.1, depth: "
                           "0.1, position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].width", "must be positive");
}

// A fuzz finding (issue 21): a crop far outside int overflowed a conversion (UBSan).
TEST(WorldTest, HugeTextureCropIsAnError) {
  expect_error(valid_world("  - {name: box, texture: box.png, texture_crop: [1e30, 0, 340, 480], "
                           "width: 0.2, height: 0.1, depth: 0.1, position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].texture_crop", "must be whole pixels");
}

// Anchors and aliases are refused in world files as in every file the project reads.
TEST(WorldTest, AliasesAreRefused) {
  expect_error("name: &n w\nwalls: []\nnodes: []\nobjects: []\nstart: *n\n", 1, "(yaml)",
               "anchors and aliases");
}

TEST(WorldTest, UnknownKeyIsATypo) {
  expect_error(valid_world("  - {name: box, texture: box.png, widht: 0.2, height: 0.1, depth: "
                           "0.1, position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].widht", "unknown key");
}

TEST(WorldTest, MissingRequiredKey) {
  expect_error(valid_world("  - {name: box, texture: box.png, height: 0.1, depth: 0.1, "
                           "position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].width", "is required");
}

TEST(WorldTest, EdgeToAMissingNode) {
  std::string text = valid_world();
  text.replace(text.find("[[1, 2]]"), 8, "[[1, 7]]");
  expect_error(text, 11, "edges[0]", "node 7 does not exist");
}

TEST(WorldTest, EdgeThroughAWall) {
  std::string text = valid_world();
  text.replace(text.find("[3, 2]}"), 7, "[5, 2]}");
  // Node 2 is now outside the room: the edge 1-2 crosses the east wall.
  expect_error(text, 11, "edges[0]", "crosses wall 'e'");
}

TEST(WorldTest, StartNodeMustExist) {
  std::string text = valid_world();
  text.replace(text.find("{node: 1}"), 9, "{node: 9}");
  expect_error(text, 14, "start.node", "does not exist");
}

TEST(WorldTest, ObjectsMayNotOverlapFurnitureButMayRestOnIt) {
  const std::string table =
      "furniture:\n  - {id: table, position: [2.0, 1.0, 0.0], width: 1.0, depth: 0.6, height: "
      "0.7}\n";
  // Resting on the table top is fine.
  EXPECT_NO_THROW(parse_world(valid_world("  - {name: box, texture: box.png, width: 0.2, height: "
                                          "0.1, depth: 0.1, position: [2.0, 1.0, 0.7]}",
                                          table),
                              "/tmp/ok.yaml"));
  expect_error(valid_world("  - {name: box, texture: box.png, width: 0.2, height: 0.1, depth: "
                           "0.1, position: [2.0, 1.0, 0.5]}",
                           table),
               13, "objects[0].position", "intersects furniture 'table'");
}

TEST(WorldTest, OptionOutOfRangeNamesTheKeyAndRange) {
  expect_error(valid_world(valid_world().substr(0, 0) +
                               "  - {name: box, texture: box.png, width: 0.2, height: 0.1, depth: "
                               "0.1, position: [2.0, 1.0, 0.0]}",
                           "camera:\n  hfov_deg: 400\n"),
               16, "camera.hfov_deg", "out of range [1, 170]");
}

TEST(WorldTest, BadColourAndCrop) {
  expect_error(valid_world("  - {name: box, texture: box.png, texture_crop: [0, 0, 400, 10], "
                           "width: 0.2, height: 0.1, depth: 0.1, position: [2.0, 1.0, 0.0]}"),
               13, "objects[0].texture_crop", "inside the 324x223 image");
  std::string text = valid_world();
  text.replace(text.find("to: [4, 0]}"), 11, "to: [4, 0], color: [300, 0, 0]}");
  expect_error(text, 4, "walls[0].color", "[0, 255]");
}

TEST(WorldTest, DoorMustBeADoorNodeAndOpen) {
  std::string text = valid_world(
      "  - {name: box, texture: box.png, width: 0.2, height: 0.1, "
      "depth: 0.1, position: [2.0, 1.0, 0.0]}",
      "doors:\n  - {id: d, node: 2, width: 0.9}\n");
  expect_error(text, 16, "doors[0].node", "not marked door: true");
  text.replace(text.find("[3, 2]}"), 7, "[3, 2.7], door: true}");
  expect_error(text, 16, "doors[0].width", "blocked by wall 'n'");
}

TEST(WorldTest, SyntaxErrorHasALine) {
  try {
    parse_world("name: x\nwalls: [\n", "/tmp/syntax.yaml");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_EQ(e.file(), "/tmp/syntax.yaml");
    EXPECT_GT(e.line(), 0);
  }
}

TEST(WorldTest, GroundTruthListsEveryObject) {
  const World w = load_world(source_dir() / "launch_scripts/worlds/office_room.yaml");
  const auto truth = lookout::sim::ground_truth(w);
  ASSERT_EQ(truth.size(), w.objects.size());
  const auto* cup = w.find_object("cup");
  for (const auto& t : truth) {
    if (t.name != "cup") continue;
    EXPECT_NEAR(t.centre.z(), cup->box.position.z() + 0.07, 1e-12);
  }
  EXPECT_NE(lookout::sim::ground_truth_yaml(w).find("name: cup"), std::string::npos);
}

// The objects file the launch files give the search says of office_room's objects what the world
// renders: the same names, sizes, uniqueness, photos and crops (one file must not drift from the
// other).
TEST(WorldTest, ShippedObjectsFileAgreesWithItsWorld) {
  const World w = load_world(source_dir() / "launch_scripts/worlds/office_room.yaml");
  // The world names the file it was made with.
  EXPECT_EQ(w.objects_file,
            (source_dir() / "launch_scripts/objects/office_room.yaml").lexically_normal().string());
  const auto known = lookout::vision::load_objects_file(w.objects_file);
  ASSERT_EQ(known.size(), w.objects.size());
  for (std::size_t i = 0; i < known.size(); ++i) {
    SCOPED_TRACE(known[i].name);
    const auto& o = w.objects[i];
    EXPECT_EQ(known[i].name, o.name);
    EXPECT_DOUBLE_EQ(known[i].width_m, o.box.width);
    EXPECT_DOUBLE_EQ(known[i].height_m, o.box.height);
    EXPECT_DOUBLE_EQ(known[i].depth_m, o.box.depth);
    EXPECT_EQ(known[i].unique, o.unique);
    ASSERT_EQ(known[i].photos.size(), 1u);
    EXPECT_EQ(known[i].photos[0].path, o.texture.texture_path);
    EXPECT_EQ(known[i].photo().size(), o.texture.texture->image().size());
  }
}

// Every key once: yaml-cpp keeps a repeated key and reads only the first, so a second `start`
// (say) would be ignored without a word.
TEST(WorldTest, KeyGivenTwiceIsAnError) {
  const std::string box =
      "  - {name: box, texture: box.png, width: 0.2, height: 0.1, depth: 0.1, position: [2.0, "
      "1.0, 0.0]}";
  expect_error(valid_world(box, "start: {node: 2}\n"), 15, "start",
               "given twice (first on line 14)");
}

TEST(WorldTest, ObjectsFileItNamesMustExist) {
  expect_error("objects_file: nowhere.yaml\n" + valid_world(), 1, "objects_file",
               "file '/tmp/nowhere.yaml' does not exist");
}
