// What one processed frame yields (spec section 7).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace trailswarm {

// Wall time of each stage of one frame, milliseconds. Stages A-C may overlap in time.
struct StageTimes {
  double conspicuity = 0;  // A: resize + C^I, C^C
  double appearance = 0;   // B: back-projection B_t through h_ref
  double motion = 0;       // C: homography + warp of the field
  double swarm = 0;        // D: p-ants -> P^I, P^C, S
  double field = 0;        // E: dynamic neural field
  double output = 0;       // F: blob extraction
  double trail = 0;        // T: the trail model (shape, region, presence)
  double learning = 0;     // G: appearance model update
  double total = 0;        // the whole process() call
};

// The trail as one shape (stage T), in input-frame pixels.
struct TrailOutline {
  bool present = false;   // a trail is judged to be in view
  float probability = 0;  // the probability that a trail is in view
  // The probability that the paper's blob lies on the trail, given a trail is in view: a logistic
  // model of the shape's cues (trail.answer_*). FrameResult::confidence is probability times it.
  float answer_probability = 0;
  // One point per map row of the trail, from the bottom of the frame upwards: the centre and the
  // left and right edges of the row, clipped to the frame. Empty when no trail is present.
  std::vector<cv::Point2f> centre, left, right;
  // The grass median of a two-track trail, which is not part of the region: its left and right
  // edges on the same rows as `left` and `right`. Empty when the trail has none.
  std::vector<cv::Point2f> median_left, median_right;
  // The centreline's curvature at the bottom of the frame, 1 / input pixel: positive when the
  // trail bends to the right as it goes up, 0 for a straight one (or none).
  double curvature = 0;
};

struct FrameResult {
  int frame_index = 0;  // 0-based since construction or reset()
  cv::Size input_size;  // the input frame's width and height
  // A trail is in view (trail.present) and the paper's blob, the biggest 8-connected part of F
  // above the threshold, exists. Without a trail the blob is not reported.
  bool found = false;
  // The masks are made only when asked for (output.masks): mask_map and region_map with input or
  // map, mask_input and region_input with input; otherwise empty (cv::Mat::empty()).
  cv::Mat mask_map;                    // CV_8U, map size, 255 inside the blob
  cv::Mat mask_input;                  // CV_8U, input size, 255 inside the blob
  cv::Point2d centroid_map{-1, -1};    // map pixels (x = column, y = row)
  cv::Point2d centroid_input{-1, -1};  // input-frame pixels
  // Principal axis of the blob in input-frame pixels, degrees in (-90, 90]: 0 = straight up the
  // image, positive when its far (upper) end leans to the right.
  double orientation_deg = 0;
  int area_map_px = 0;       // blob pixels at map size
  double area_input_px = 0;  // blob area scaled to input-frame pixels
  // The trail region, CV_8U, 255 inside: the trail's shape (trail), each row filled between its
  // edges, off the ego vehicle; no pixels without a trail. With trail.enabled false: the blob
  // grown through the pixels whose learned trail colour B exceeds output.region_threshold
  // (output.region: appearance), or whose F does (output.region: field; the base model, which
  // has no B, always), 8-connected to the blob (empty masks without a blob).
  cv::Mat region_map, region_input;
  int region_area_map_px = 0;
  double region_area_input_px = 0;
  // The trail's direction from a least-squares centreline x = a + b y through the region's (so
  // the trail shape's) per-row mean column over the lower two thirds of the rows (the near part a
  // robot steers by), in input-frame pixels: 0 = straight up the image, positive when the trail
  // leans right as it goes up (like orientation_deg). None without 5 region rows there.
  std::optional<double> heading_deg;
  // How sure the detector is that its answer is right, in [0, 1]: that a trail is in view and the
  // blob lies on it, trail.probability * trail.answer_probability. With
  // trail.enabled false: the frame's trail evidence (how much more trail-coloured the
  // pheromone's pixels are than the frame's pixels off the ego vehicle); 0 without a blob and
  // while no trail colours are learned (a sequence's first frame, the base model).
  float confidence = 0;
  TrailOutline trail;                           // the trail model's shape and presence
  float max_activation = 0;                     // max of F
  cv::Matx33d homography = cv::Matx33d::eye();  // H_{t-1 -> t} in map coordinates
  bool motion_ok = true;  // false: estimation failed and the identity was used
  bool learned = false;   // the learning gate opened and h_ref was updated
  StageTimes times;
};

// Read-only views of the last frame's maps (all CV_32F at map size, values in [0,1]).
struct DebugMaps {
  cv::Mat conspicuity_intensity;  // C^I
  cv::Mat conspicuity_colour;     // C^C
  cv::Mat backprojection;         // B
  cv::Mat pheromone_intensity;    // P^I
  cv::Mat pheromone_colour;       // P^C
  cv::Mat saliency;               // S
  cv::Mat field;                  // F
  // The trail model's per-pixel evidence E (trail against background), any sign; empty without
  // the trail model.
  cv::Mat trail_evidence;
};

}  // namespace trailswarm
