// The objects file (docs/objects_format.md): what a robot knows of its objects, and the errors a
// malformed file gets (file, line, key).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/yaml_reader.hpp"
#include "vision/objects_file.hpp"

using namespace lookout::vision;
namespace fs = std::filesystem;

namespace {

const fs::path kSource =
    std::getenv("LOOKOUT_SOURCE_DIR") ? std::getenv("LOOKOUT_SOURCE_DIR") : ".";
const std::string kPhotos = "/usr/share/doc/opencv-doc/examples/data";

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("lookout-objects-" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

// The message of the YamlError loading `text` throws ("" when it loads).
std::string error_of(const std::string& name, const std::string& text) {
  try {
    load_objects_file(write(name, text));
  } catch (const lookout::common::YamlError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ObjectsFile, TheShippedFileLoads) {
  const auto objects = load_objects_file(kSource / "launch_scripts/objects/office_room.yaml");
  ASSERT_EQ(objects.size(), 6u);
  EXPECT_EQ(objects[0].name, "book");
  EXPECT_DOUBLE_EQ(objects[0].width_m, 0.25);
  EXPECT_DOUBLE_EQ(objects[0].depth_m, 0.04);
  EXPECT_TRUE(objects[0].unique);
  ASSERT_EQ(objects[2].name, "mousepad");
  // The crop is applied: 512 x 420 of baboon.jpg.
  EXPECT_EQ(objects[2].photo().cols, 512);
  EXPECT_EQ(objects[2].photo().rows, 420);
}

TEST(ObjectsFile, SeveralPhotosAndRelativePaths) {
  const auto objects = load_objects_file(write("several", "photo_dir: " + kPhotos + R"(
objects:
  - name: box
    width: 0.19
    height: 0.13
    depth: 0.07
    unique: false
    photos: [box.png, {file: box_in_scene.png, crop: [100, 100, 120, 140]}]
)"));
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_FALSE(objects[0].unique);
  ASSERT_EQ(objects[0].photos.size(), 2u);
  EXPECT_EQ(objects[0].photos[0].path, kPhotos + "/box.png");
  EXPECT_EQ(objects[0].photos[1].image.cols, 120);
  EXPECT_EQ(objects[0].photos[1].image.rows, 140);
}

TEST(ObjectsFile, WhatWriteObjectsFileWritesLoadsBack) {
  const std::vector<ObjectEntry> entries = {
      {"it's", 0.25, 0.2, 0.04, true, {{kPhotos + "/box.png", {}}}},
      {"cup", 0.1, 0.14, 0.1, false, {{kPhotos + "/fruits.jpg", {86, 0, 340, 480}}}}};
  const auto objects = load_objects_file(write("written", write_objects_file(entries)));
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "it's");
  EXPECT_DOUBLE_EQ(objects[0].height_m, 0.2);
  EXPECT_FALSE(objects[1].unique);
  EXPECT_EQ(objects[1].photo().cols, 340);
}

TEST(ObjectsFile, ErrorsNameFileLineAndKey) {
  const std::string head = "photo_dir: " + kPhotos + "\nobjects:\n";
  auto e =
      error_of("typo", head + "  - {name: a, widht: 1, height: 1, depth: 1, photos: [box.png]}\n");
  EXPECT_NE(e.find(":3: objects[0].widht: unknown key"), std::string::npos) << e;
  e = error_of("size", head + "  - {name: a, width: -1, height: 1, depth: 1, photos: [box.png]}\n");
  EXPECT_NE(e.find("objects[0].width: must be positive"), std::string::npos) << e;
  e = error_of("photo", head + "  - {name: a, width: 1, height: 1, depth: 1, photos: [no.png]}\n");
  EXPECT_NE(e.find("objects[0].photos[0]: photo '" + kPhotos + "/no.png' does not exist"),
            std::string::npos)
      << e;
  e = error_of("nophoto", head + "  - {name: a, width: 1, height: 1, depth: 1, photos: []}\n");
  EXPECT_NE(e.find("objects[0].photos: needs at least one photo"), std::string::npos) << e;
  e = error_of("crop", head +
                           "  - {name: a, width: 1, height: 1, depth: 1,\n"
                           "     photos: [{file: box.png, crop: [0, 0, 9999, 10]}]}\n");
  EXPECT_NE(e.find("objects[0].photos[0].crop: crop must lie inside the"), std::string::npos) << e;
  e = error_of("hugecrop", head +
                               "  - {name: a, width: 1, height: 1, depth: 1,\n"
                               "     photos: [{file: box.png, crop: [1e30, 0, 340, 480]}]}\n");
  EXPECT_NE(e.find("must be whole pixels"), std::string::npos) << e;
  e = error_of("twice", head +
                            "  - {name: a, width: 1, height: 1, depth: 1, photos: [box.png]}\n"
                            "  - {name: a, width: 1, height: 1, depth: 1, photos: [box.png]}\n");
  EXPECT_NE(e.find(":4: objects[1].name: 'a' is named twice"), std::string::npos) << e;
  e = error_of("empty", "objects: []\n");
  EXPECT_NE(e.find("objects: must name at least one object"), std::string::npos) << e;
  e = error_of("syntax", "objects: [\n");
  EXPECT_NE(e.find("(syntax)"), std::string::npos) << e;
  e = error_of("root", "- 1\n");
  EXPECT_NE(e.find("(root): must be a mapping"), std::string::npos) << e;
  e = error_of("key", "? [k]\n: 1\n");
  EXPECT_NE(e.find("keys must be plain names"), std::string::npos) << e;
  e = error_of("alias", head +
                            "  - &o {name: a, width: 1, height: 1, depth: 1, photos: [box.png]}\n"
                            "  - *o\n");
  EXPECT_NE(e.find(":3: (yaml): anchors and aliases"), std::string::npos) << e;
  EXPECT_THROW(load_objects_file("/nonexistent/objects.yaml"), lookout::common::YamlError);
}
