#include "viz/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "tests/common/test_util.h"

namespace viz {
namespace {

namespace fs = std::filesystem;

// A fresh empty folder for one test, removed afterwards.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("primgrasp_viz_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Image RandomImage(int width, int height, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  Image image = Image::Filled(width, height, Color{});
  for (auto& v : image.rgb) v = static_cast<std::uint8_t>(byte(rng));
  return image;
}

TEST(ImageTest, TileLaysPanelsOutRowByRowCentredInEqualCells) {
  const Image red = Image::Filled(4, 2, {255, 0, 0}), green = Image::Filled(2, 2, {0, 255, 0}),
              blue = Image::Filled(4, 4, {0, 0, 255});
  const int gap = 1;
  const Image t = Tile({red, green, blue}, 2, Color{9, 9, 9}, gap);
  // Cells are 4x4 (the largest panel); 2 columns, 2 rows, gaps around and between.
  EXPECT_EQ(t.width, 2 * 4 + 3 * gap);
  EXPECT_EQ(t.height, 2 * 4 + 3 * gap);
  EXPECT_EQ(t.At(0, 0), (Color{9, 9, 9}));
  EXPECT_EQ(t.At(1, 2), (Color{255, 0, 0}));  // red centred vertically: rows 1 + 1 .. 1 + 2
  EXPECT_EQ(t.At(1, 1), (Color{9, 9, 9}));
  EXPECT_EQ(t.At(6 + 1, 1 + 1), (Color{0, 255, 0}));  // green centred in cell 2
  EXPECT_EQ(t.At(6, 1 + 1), (Color{9, 9, 9}));
  EXPECT_EQ(t.At(1, 6), (Color{0, 0, 255}));  // blue starts the second row
  EXPECT_EQ(t.At(10, 10), (Color{9, 9, 9}));  // the empty fourth cell
}

TEST(ImageTest, TileRejectsBadInput) {
  EXPECT_THROW_MESSAGE(Tile({}, 2), "Tile: no panels");
  EXPECT_THROW_MESSAGE(Tile({Image::Filled(1, 1, {})}, 0), "columns must be >= 1; got 0");
  Image broken = Image::Filled(2, 2, {});
  broken.rgb.pop_back();
  EXPECT_THROW_MESSAGE(Tile({Image::Filled(1, 1, {}), broken}, 2), "panel 1: .*2x2 with 11 bytes");
}

TEST(ImageTest, WritePngRoundTripsEveryPixel) {
  const ScratchDir dir("roundtrip");
  const Image image = RandomImage(37, 23, 3);
  const std::string path = (dir.path() / "random.png").string();
  WritePng(path, image);
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  ASSERT_EQ(bgr.cols, image.width);
  ASSERT_EQ(bgr.rows, image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      ASSERT_EQ(image.At(x, y), (Color{p[2], p[1], p[0]})) << x << ", " << y;
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(ImageTest, WritePngIntoAMissingFolderThrowsNamingItAndLeavesNothing) {
  const ScratchDir dir("missing");
  const std::string path = (dir.path() / "no_such_folder" / "a.png").string();
  EXPECT_THROW_MESSAGE(WritePng(path, RandomImage(4, 4, 1)), "no_such_folder/a.png");
  EXPECT_THROW(WritePng(path, RandomImage(4, 4, 1)), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ImageTest, WritePngOverAFolderThrowsAndLeavesNoTemporaryFile) {
  // The temporary file can be written but not renamed onto the folder in its way.
  const ScratchDir dir("blocked");
  const fs::path blocked = dir.path() / "picture.png";
  fs::create_directory(blocked);
  EXPECT_THROW_MESSAGE(WritePng(blocked.string(), RandomImage(4, 4, 1)), "picture.png");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  EXPECT_TRUE(fs::is_directory(blocked));
}

TEST(ImageTest, WritePngRejectsAnInvalidImage) {
  const ScratchDir dir("invalid");
  Image image;
  EXPECT_THROW_MESSAGE(WritePng((dir.path() / "x.png").string(), image), "x.png: image must be");
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ImageTest, AtRejectsPixelsOutside) {
  const Image image = Image::Filled(3, 2, {1, 2, 3});
  EXPECT_EQ(image.At(2, 1), (Color{1, 2, 3}));
  EXPECT_THROW_MESSAGE(image.At(3, 0), "pixel \\(3, 0\\) outside 3x2");
}

}  // namespace
}  // namespace viz
