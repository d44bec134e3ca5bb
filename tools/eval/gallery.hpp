// The failure gallery: for the worst sequences of the first variant, its run 0 is replayed and
// failing frames are saved as one PNG each, three panels side by side:
//   the frame with the ground-truth outline (green), the blob (red, filled and outlined), the
//   trail region's outline and the heading arrow from the bottom centre (yellow);
//   the ground truth (white = trail) with the blob and region outlines;
//   the field F (colour map, blue 0 to red 1) with the blob and region outlines.
#pragma once

#include <filesystem>
#include <vector>

#include "tools/eval/evaluate.hpp"
#include "tools/eval/report.hpp"

namespace trailswarm::eval {

// Writes <dir>/<rank>_<sequence>_f<frame>.png for up to `frames` evenly spread failing counted
// frames of each of the `sequences` worst sequences; returns the files written.
std::vector<std::filesystem::path> write_gallery(const std::filesystem::path& dir,
                                                 const std::vector<SequenceSpec>& specs,
                                                 const Variant& variant,
                                                 const VariantSummary& summary, int sequences = 6,
                                                 int frames = 4);

}  // namespace trailswarm::eval
