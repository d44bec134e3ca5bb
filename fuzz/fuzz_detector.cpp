// Fuzzes Detector::process on frames built from the fuzz bytes: a 16-byte header chooses the
// frame's type and size, a small valid configuration (processing and map sizes, swarm size,
// variants, pixel limit) and whether an external saliency map is passed; the remaining bytes are
// the pixels, repeated to fill the frame. Each input runs 1-3 frames on a fresh detector.
// Allowed outcomes: ConfigError from the constructor (a combination validate() rejects),
// InputError for a frame that is not CV_8UC3, empty or above frame.max_input_pixels; otherwise a
// finite, consistent result. Anything else aborts (or escapes as an exception) and is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include <opencv2/core.hpp>
#include <trailswarm/threads.hpp>

#include "pipeline/detector.hpp"

namespace {

using trailswarm::Config;

constexpr std::size_t kHeader = 16;

// The frame's bytes: `pixels` cycled, rotated by `shift` (so later frames move).
cv::Mat make_mat(int rows, int cols, int type, const std::uint8_t* pixels, std::size_t n,
                 std::size_t shift) {
  cv::Mat m(rows, cols, type, cv::Scalar::all(0));
  if (n == 0 || m.empty()) return m;
  std::uint8_t* out = m.data;
  const std::size_t bytes = m.total() * m.elemSize();
  for (std::size_t i = 0; i < bytes; ++i) out[i] = pixels[(i + shift) % n];
  return m;
}

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static trailswarm::ThreadLimit one_thread(1);  // deterministic and reproducible
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kHeader) return 0;
  const std::uint8_t* h = data;
  static const int kTypes[8] = {CV_8UC3, CV_8UC3, CV_8UC3,  CV_8UC3,
                                CV_8UC1, CV_8UC4, CV_16UC3, CV_32FC3};
  const int type = kTypes[h[0] % 8];
  const int cols = h[1] % 97, rows = h[2] % 97;  // 0: an empty frame
  const int frames = 1 + h[3] % 3;

  Config config;
  config.motion.enabled = h[3] & 4;
  config.model = (h[3] & 8) ? trailswarm::Model::kBase : trailswarm::Model::kAdaptive;
  config.saliency =
      (h[3] & 16) ? trailswarm::SaliencySource::kConspicuity : trailswarm::SaliencySource::kSwarm;
  config.output.threshold_mode =
      (h[3] & 32) ? trailswarm::BlobThreshold::kRelative : trailswarm::BlobThreshold::kAbsolute;
  config.conspicuity.normalisation =
      (h[3] & 64) ? trailswarm::Normalisation::kMinMax : trailswarm::Normalisation::kItti;
  const bool external = h[3] & 128;
  config.frame.processing_width = 32 + h[4] % 65;
  config.frame.processing_height = 32 + h[5] % 65;
  config.frame.map_width = 16 + h[6] % (config.frame.processing_width - 15);
  config.frame.map_height = 12 + h[7] % (config.frame.processing_height - 11);
  config.swarm.rounds = 1 + h[8] % 8;
  config.swarm.iterations = 1 + h[9] % 24;
  config.swarm.batch_size = 1 + h[10] % 8;
  config.field.steps = 1 + h[11] % 4;
  config.conspicuity.opponency =
      (h[11] & 8) ? trailswarm::Opponency::kContrast : trailswarm::Opponency::kItti;
  config.conspicuity.centre_levels = {h[12] % 4};
  config.conspicuity.surround_deltas = {1 + (h[12] >> 2) % 3};
  if (h[13] % 4 == 0) config.frame.max_input_pixels = 1 + h[13];
  config.seed = h[14] | (h[15] << 8);

  std::unique_ptr<trailswarm::Detector> detector;
  try {
    detector = std::make_unique<trailswarm::Detector>(config);
  } catch (const trailswarm::ConfigError&) {
    return 0;
  }
  const std::uint8_t* pixels = data + kHeader;
  const std::size_t n = size - kHeader;
  const bool acceptable =
      type == CV_8UC3 && rows > 0 && cols > 0 && rows * cols <= config.frame.max_input_pixels;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat frame = make_mat(rows, cols, type, pixels, n, 3 * f);
    const trailswarm::FrameResult* r = nullptr;
    try {
      if (external) {
        const cv::Mat saliency = make_mat(1 + h[15] % 40, 1 + h[14] % 40, CV_8UC1, pixels, n, f);
        r = &detector->process(frame, saliency);
      } else {
        r = &detector->process(frame);
      }
    } catch (const trailswarm::InputError&) {
      check(!acceptable);
      continue;
    }
    check(acceptable);
    check(std::isfinite(r->max_activation) && r->max_activation >= 0 && r->max_activation <= 1);
    check(r->mask_input.size() == frame.size());
    check(r->frame_index == f);
    if (r->found) {
      check(std::isfinite(r->orientation_deg) && std::abs(r->orientation_deg) <= 90);
      check(r->centroid_input.x >= -0.5 && r->centroid_input.x <= cols - 0.5);
      check(r->centroid_input.y >= -0.5 && r->centroid_input.y <= rows - 0.5);
      check(r->area_map_px > 0);
    }
    check(cv::checkRange(detector->debug_maps().field));
  }
  return 0;
}
