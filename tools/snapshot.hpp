// The last frame's view (overlay or mosaic) saved as an image.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace trailswarm {

// width > 0: scaled to that width with colours reduced to 32 levels per channel, which keeps a
// PNG for documentation small. Throws OutputError when the image cannot be written.
void write_snapshot(const std::filesystem::path& file, const cv::Mat& view, int width);

}  // namespace trailswarm
