// One frame's result as a row of frames.csv and as a line of the JSON-lines output.
#pragma once

#include <string>

#include <trailswarm/types.hpp>

namespace trailswarm {

// The header of frames.csv and one row; the ms_ columns are the only non-deterministic ones.
// The trail's columns follow the older ones (README.md lists them); its samples at fixed heights
// are taken at fractions of the input frame's height (r.input_size): no mask is read.
std::string csv_header();
std::string csv_row(const FrameResult& r);
// A frames.csv line (header or row) without its timing columns (the ms_ ones), which are the
// only ones that differ between runs.
std::string without_timing(const std::string& csv_line);
// One line of the JSON-lines output: the CSV's values (booleans as true/false, at the CSV's
// decimals) except the trail's samples, the homography (row-major), the stage times under "ms"
// and the trail under "trail" (present, probability, curvature, and its whole centre, left and
// right as [[x, y], ...], bottom first); null for a value that is not a finite number, and for
// no heading.
std::string json_row(const FrameResult& r);

}  // namespace trailswarm
