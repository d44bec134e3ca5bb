// One frame's result as a row of frames.csv and as a line of the JSON-lines output.
#pragma once

#include <string>

#include <trailswarm/types.hpp>

namespace trailswarm {

// The header of frames.csv and one row; the ms_ columns are the only non-deterministic ones.
std::string csv_header();
std::string csv_row(const FrameResult& r);
// A frames.csv line (header or row) without its timing columns (ms_total and after), which are
// the only ones that differ between runs.
std::string without_timing(const std::string& csv_line);
// One line of the JSON-lines output: the CSV's values (booleans as true/false), the homography
// (row-major) and the stage times under "ms". Written by hand (only numbers, true/false and
// null: nothing to escape), as it is on the per-frame path.
std::string json_row(const FrameResult& r);

}  // namespace trailswarm
