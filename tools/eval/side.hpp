// The trail's side (the redtail: check): whether the trail lies left of, in or right of the middle
// of the view, from a method's centreline, and the side the labels of a redtail-style folder give.
//
// The side is read from the trail's near part, where the robot would step onto it: the
// centreline's mean x over the lower third of the frame's rows, as a fraction of the width. The
// far part says where the trail heads, not where it is: a camera moved sideways off a straight
// trail sees it converge to the middle of the horizon whichever side it starts on. The middle
// quarter of the width, [3/8, 5/8], is the centre: a trail a robot would follow straight ahead.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace trailswarm::eval {

enum class Side { kLeft, kCentre, kRight };
const char* side_name(Side side);  // "left", "centre", "right"

constexpr double kNearRows = 2.0 / 3;       // the near part: rows y >= kNearRows * height
constexpr double kCentreHalfWidth = 0.125;  // centre: |x - 0.5| <= this (fractions of the width)

// The mean x of the centreline points (frame pixels) in the lower third of the frame's rows, as a
// fraction of the width; with to_still (frame pixels -> the still's coordinates scaled to [0,1],
// for a view that moves over a still), the points' x in the still. NaN without a point there.
float near_position(const std::vector<cv::Point2f>& centre, cv::Size frame,
                    const cv::Matx33d* to_still = nullptr);
// The side of a near position (NaN: none).
std::optional<Side> side_at(float near_position);

// A region's centreline (CV_8U, non-zero inside): each row's mean column, bottom row first.
std::vector<cv::Point2f> region_centreline(const cv::Mat& region);

// The side a phrase judged by eye gives (DERIVED_labels.csv's trail_position_seen_by_eye): its
// first side word, left, right or centre (also center, centred, centered, middle); "slightly"
// just before left or right means centre, an offset within the centre band ("slightly right of
// centre running straight ahead"). Throws std::invalid_argument for a phrase without a side word.
Side side_seen_by_eye(const std::string& phrase);

struct SideLabel {
  std::string file;  // the image, relative to the labels file's folder
  Side side = Side::kCentre;
};

// DERIVED_labels.csv: columns file and trail_position_seen_by_eye (the side, by the rule above),
// and optionally rotation_label_from_name and translation_label_from_name (left, center or
// right; empty: none), which the side must agree with: a camera rotated left sees the trail on
// its right (and rotated right, on its left; centre, in the centre), a camera moved left sees it
// on its right or, moved a little, in the centre. Throws DatasetError (dataset.hpp) naming the
// file and line for a missing file or column, a malformed or contradictory row, a file named
// twice, or no row.
std::vector<SideLabel> read_side_labels(const std::filesystem::path& csv);

}  // namespace trailswarm::eval
