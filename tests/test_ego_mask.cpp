// The ego-vehicle mask: reading it (and refusing what it cannot use), scaling, the per-column
// creation row, the fill, and that no stage of the detector reaches the vehicle.
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/detector.hpp"
#include "pipeline/ego_mask.hpp"
#include "tests/scratch_path.hpp"
#include "tools/demo_sequence.hpp"

namespace trailswarm {
namespace {

using testing_scratch::scratch_path;
using testing_scratch::ScratchFile;

const cv::Size kProcessing{320, 240}, kMap{64, 48};

Config with_mask(const std::string& file, float bottom = 0) {
  Config config;
  config.frame.ego_mask = file;
  config.frame.ego_bottom = bottom;
  return config;
}

// Writes image to a scratch file and returns its path.
std::string write_image(const ScratchFile& file, const cv::Mat& image) {
  EXPECT_TRUE(cv::imwrite(file.string(), image)) << file.string();
  return file.string();
}

void expect_config_error(const Config& config, const std::string& fragment) {
  try {
    EgoMask mask(config, kProcessing, kMap);
    ADD_FAILURE() << "no error for a mask that should be refused (" << fragment << ")";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(EgoMask, NoneByDefault) {
  const EgoMask mask(Config{}, kProcessing, kMap);
  EXPECT_TRUE(mask.empty());
  for (int b : mask.bottom()) EXPECT_EQ(b, kMap.height - 1);
}

TEST(EgoMask, RefusesMissingCorruptSixteenBitAndFullMasks) {
  expect_config_error(with_mask("/nonexistent/hood.png"), "does not exist");

  const ScratchFile corrupt("corrupt_mask.png"), wide("mask16.png"), full("mask_full.png");
  std::ofstream(corrupt.string()) << "not a png";
  expect_config_error(with_mask(corrupt.string()), "not an image");

  write_image(wide, cv::Mat(48, 64, CV_16U, cv::Scalar(0)));
  expect_config_error(with_mask(wide.string()), "not an 8-bit image");

  write_image(full, cv::Mat(48, 64, CV_8U, cv::Scalar(255)));
  expect_config_error(with_mask(full.string()), "covers every column");
}

TEST(EgoMask, BottomRowsAndImageAreScaledToBothSizes) {
  // A hood over the right half's bottom quarter, drawn at another resolution and in colour.
  cv::Mat hood(100, 200, CV_8UC3, cv::Scalar::all(0));
  hood(cv::Rect(100, 75, 100, 25)).setTo(cv::Scalar(0, 0, 7));
  const ScratchFile file("hood.png");
  const EgoMask mask(with_mask(write_image(file, hood), 0.125f), kProcessing, kMap);
  ASSERT_FALSE(mask.empty());
  EXPECT_EQ(mask.map().size(), kMap);
  EXPECT_EQ(mask.processing().size(), kProcessing);
  // Left half: only the bottom 1/8 (6 of 48 rows); right half: the bottom quarter (12 rows).
  EXPECT_EQ(mask.bottom()[10], kMap.height - 1 - 6);
  EXPECT_EQ(mask.bottom()[50], kMap.height - 1 - 12);
  EXPECT_EQ(cv::countNonZero(mask.processing().row(kProcessing.height - 1)), kProcessing.width);
  EXPECT_EQ(cv::countNonZero(mask.processing().row(0)), 0);
  // Clearance: zero on the vehicle, growing above it.
  EXPECT_EQ(mask.clearance().at<float>(kMap.height - 1, 10), 0.0f);
  EXPECT_NEAR(mask.clearance().at<float>(kMap.height - 1 - 6 - 4, 10), 5.0f, 1e-3);
}

// Any vehicle pixel under a map or processing pixel masks it, also for a 0/1 mask (what
// labelling tools write) whose hood edge falls inside a pixel and for a 1-pixel pole.
TEST(EgoMask, AnyVehiclePixelUnderAPixelMasksIt) {
  const cv::Size processing(320, 240), map(160, 120);  // a quarter and an eighth of 640x480
  cv::Mat labels = cv::Mat::zeros(480, 640, CV_8U);
  labels.rowRange(403, 480).setTo(1);           // map row 100 holds source rows 400-403
  labels(cv::Rect(321, 200, 1, 203)).setTo(1);  // a pole: map column 80, processing 160
  const ScratchFile file("zero_one.png");
  const EgoMask mask(with_mask(write_image(file, labels)), processing, map);
  for (const auto& [size, scale] : {std::pair{map, 4}, std::pair{processing, 2}}) {
    cv::Mat expected = cv::Mat::zeros(size, CV_8U);
    expected.rowRange(403 / scale, size.height).setTo(255);
    expected(cv::Rect(321 / scale, 200 / scale, 1, 403 / scale - 200 / scale)).setTo(255);
    const cv::Mat& actual = size == map ? mask.map() : mask.processing();
    EXPECT_EQ(cv::countNonZero(actual != expected), 0) << size;
  }
  // clear() zeroes exactly the map's vehicle pixels, in float and byte maps.
  for (const int type : {CV_32F, CV_8U}) {
    cv::Mat ones(map, type, cv::Scalar(1));
    mask.clear(ones);
    EXPECT_EQ(cv::countNonZero((ones == 0) != mask.map()), 0) << type;
  }
}

TEST(EgoMask, FillCopiesThePixelAboveTheVehicleAndClearZeroesMaps) {
  const EgoMask mask(with_mask("", 0.25f), kProcessing, kMap);
  cv::Mat frame(kProcessing, CV_8UC3);
  cv::randu(frame, 0, 256);
  const cv::Mat before = frame.clone();
  mask.fill(frame);
  const int first = kProcessing.height - kProcessing.height / 4;
  for (int x = 0; x < kProcessing.width; x += 37)
    for (int y = 0; y < kProcessing.height; y += 7) {
      const cv::Vec3b expected =
          y < first ? before.at<cv::Vec3b>(y, x) : before.at<cv::Vec3b>(first - 1, x);
      EXPECT_EQ(frame.at<cv::Vec3b>(y, x), expected) << x << "," << y;
    }
  cv::Mat map(kMap, CV_32F, cv::Scalar(1.0f));
  mask.clear(map);
  EXPECT_EQ(cv::countNonZero(map), kMap.area() - kMap.width * (kMap.height / 4));
}

TEST(EgoMask, ConfigFilePathsAreRelativeToTheFile) {
  const std::filesystem::path folder = scratch_path("ego_config");
  std::filesystem::create_directories(folder);
  cv::imwrite((folder / "hood.png").string(), cv::Mat(48, 64, CV_8U, cv::Scalar(0)));
  std::ofstream(folder / "camera.yaml") << "frame:\n  ego_mask: hood.png\n";
  const Config config = Config::load((folder / "camera.yaml").string());
  EXPECT_EQ(config.frame.ego_mask, (folder / "hood.png").string());
  EXPECT_NO_THROW(EgoMask(config, kProcessing, kMap));
  std::filesystem::remove_all(folder);
}

// No stage reaches the vehicle: the saliency, the field, the blob and the region are zero on it,
// and the demo's trail is still found above it.
TEST(EgoMask, DetectorIgnoresTheVehicle) {
  Config config = with_mask("", 0.2f);
  Detector detector(config);
  const demo::DemoSequence sequence{demo::DemoOptions{}};
  int found = 0;
  for (int i = 0; i < 40; ++i) {
    const FrameResult& r = detector.process(sequence.frame(i).bgr);
    found += r.found;
    const int rows = static_cast<int>(std::lround(0.2 * r.mask_map.rows));
    const cv::Rect vehicle(0, r.mask_map.rows - rows, r.mask_map.cols, rows);
    ASSERT_EQ(cv::countNonZero(r.mask_map(vehicle)), 0) << "frame " << i;
    ASSERT_EQ(cv::countNonZero(r.region_map(vehicle)), 0) << "frame " << i;
    const DebugMaps maps = detector.debug_maps();
    ASSERT_EQ(cv::countNonZero(maps.saliency(vehicle)), 0) << "frame " << i;
    ASSERT_EQ(cv::countNonZero(maps.field(vehicle) > 0), 0) << "frame " << i;
  }
  EXPECT_GE(found, 30);
}

// An external saliency map that covers the vehicle is cleared there too.
TEST(EgoMask, ExternalSaliencyIsClearedOnTheVehicle) {
  Detector detector(with_mask("", 0.2f));
  const demo::DemoSequence sequence{demo::DemoOptions{}};
  const cv::Mat everywhere(detector.config().frame.map_height, detector.config().frame.map_width,
                           CV_32F, cv::Scalar(1.0f));
  for (int i = 0; i < 5; ++i) {
    const FrameResult& r = detector.process(sequence.frame(i).bgr, everywhere);
    const int rows = static_cast<int>(std::lround(0.2 * r.mask_map.rows));
    const cv::Rect vehicle(0, r.mask_map.rows - rows, r.mask_map.cols, rows);
    ASSERT_EQ(cv::countNonZero(detector.debug_maps().saliency(vehicle)), 0) << "frame " << i;
    ASSERT_EQ(cv::countNonZero(r.mask_map(vehicle)), 0) << "frame " << i;
  }
}

}  // namespace
}  // namespace trailswarm
