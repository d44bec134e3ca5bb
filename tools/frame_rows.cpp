#include "tools/frame_rows.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace trailswarm {
namespace {

// heading_deg with 3 decimals, or `none` without a heading.
std::string heading_text(const FrameResult& r, const char* none) {
  if (!r.heading_deg) return none;
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *r.heading_deg);
  return text;
}

// The heights, as fractions of the frame's height from its top, of frames.csv's trail samples
// between the bottom and the top (their columns _75 and _50).
constexpr double kSampledHeights[] = {0.75, 0.5};

// `value` after a comma, printed with `format`; only the comma for none.
void append(std::string& row, const char* format, std::optional<double> value) {
  row += ',';
  if (!value) return;
  char text[512];  // the largest double with 6 decimals fits
  std::snprintf(text, sizeof text, format, *value);
  row += text;
}

// The x of an outline (points bottom first, y falling) at height y, linear between the two
// points around it; none where the outline does not reach.
std::optional<double> x_at(const std::vector<cv::Point2f>& points, double y) {
  for (std::size_t k = 1; k < points.size(); ++k) {
    const cv::Point2f &below = points[k - 1], &above = points[k];
    if (y > below.y || y < above.y) continue;
    const double t = (below.y - y) / (below.y - above.y);
    return below.x + t * (above.x - below.x);
  }
  return std::nullopt;
}

// The trail's columns after ms_trail: presence, curvature, and the outline where a robot steers
// by it (see csv_header).
void append_trail(std::string& row, const TrailOutline& trail, int frame_height) {
  row += trail.present ? ",1" : ",0";
  append(row, "%.4f", trail.probability);
  append(row, "%.6g", trail.curvature);
  const std::vector<cv::Point2f>* outline[] = {&trail.centre, &trail.left, &trail.right};
  for (const auto* points : outline)
    append(row, "%.3f", points->empty() ? std::optional<double>() : points->front().x);
  for (const double fraction : kSampledHeights)
    for (const auto* points : outline)
      append(row, "%.3f", x_at(*points, fraction * frame_height - 0.5));
  const bool none = trail.centre.empty();
  append(row, "%.3f", none ? std::optional<double>() : trail.centre.back().x);
  append(row, "%.3f", none ? std::optional<double>() : trail.centre.back().y);
}

}  // namespace

std::string csv_header() {
  return "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
         "heading_deg,confidence,ms_total,"
         "ms_conspicuity,ms_appearance,ms_motion,ms_swarm,ms_field,ms_output,ms_learning,"
         // appended after the stage times, so that scripts reading the columns above still work
         "ms_trail,trail_present,trail_probability,curvature,"
         "centre_x_bottom,left_x_bottom,right_x_bottom,centre_x_75,left_x_75,right_x_75,"
         "centre_x_50,left_x_50,right_x_50,centre_x_top,centre_y_top";
}

std::string csv_row(const FrameResult& r) {
  char line[512];
  const StageTimes& t = r.times;
  std::snprintf(line, sizeof line,
                "%d,%d,%.3f,%.3f,%.3f,%.1f,%.6f,%d,%d,%.1f,%s,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                "%.3f,%.3f",
                r.frame_index, r.found ? 1 : 0, r.centroid_input.x, r.centroid_input.y,
                r.orientation_deg, r.area_input_px, r.max_activation, r.motion_ok ? 1 : 0,
                r.learned ? 1 : 0, r.region_area_input_px, heading_text(r, "").c_str(),
                r.confidence, t.total, t.conspicuity, t.appearance, t.motion, t.swarm, t.field,
                t.output, t.learning);
  std::string row = line;
  append(row, "%.3f", t.trail);
  append_trail(row, r.trail, r.input_size.height);
  return row;
}

std::string without_timing(const std::string& csv_line) {
  static const std::vector<bool> timing = [] {
    std::vector<bool> columns;
    std::istringstream header(csv_header());
    for (std::string name; std::getline(header, name, ',');)
      columns.push_back(name.starts_with("ms_"));
    return columns;
  }();
  std::string kept;
  bool first = true;
  for (std::size_t column = 0, start = 0;; ++column) {
    const std::size_t end = csv_line.find(',', start);
    if (column >= timing.size() || !timing[column]) {
      if (!first) kept += ',';
      kept.append(csv_line, start, end - start);
      first = false;
    }
    if (end == std::string::npos) return kept;
    start = end + 1;
  }
}

std::string json_row(const FrameResult& r) {
  // The number as printf writes it (the CSV's decimals, the homography's 9 significant digits);
  // one that is not finite becomes null (nlohmann writes it so).
  auto written = [](double value, const char* format) {
    if (!std::isfinite(value)) return value;
    char text[512];  // the largest double with 6 decimals fits
    std::snprintf(text, sizeof text, format, value);
    return std::strtod(text, nullptr);
  };
  // An outline as [[x, y], ...], bottom first.
  auto points = [&](const std::vector<cv::Point2f>& outline) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const cv::Point2f& p : outline)
      list.push_back(nlohmann::ordered_json::array({written(p.x, "%.3f"), written(p.y, "%.3f")}));
    return list;
  };
  const StageTimes& t = r.times;
  nlohmann::ordered_json homography = nlohmann::ordered_json::array();
  for (int i = 0; i < 9; ++i) homography.push_back(written(r.homography.val[i], "%.9g"));
  const nlohmann::ordered_json row = {
      {"frame", r.frame_index},
      {"found", r.found},
      {"cx", written(r.centroid_input.x, "%.3f")},
      {"cy", written(r.centroid_input.y, "%.3f")},
      {"orientation_deg", written(r.orientation_deg, "%.3f")},
      {"area_px", written(r.area_input_px, "%.1f")},
      {"max_activation", written(r.max_activation, "%.6f")},
      {"motion_ok", r.motion_ok},
      {"learned", r.learned},
      {"region_px", written(r.region_area_input_px, "%.1f")},
      {"heading_deg",
       r.heading_deg ? nlohmann::ordered_json(written(*r.heading_deg, "%.3f")) : nullptr},
      {"confidence", written(r.confidence, "%.4f")},
      {"homography", homography},
      {"ms",
       {{"total", written(t.total, "%.3f")},
        {"conspicuity", written(t.conspicuity, "%.3f")},
        {"appearance", written(t.appearance, "%.3f")},
        {"motion", written(t.motion, "%.3f")},
        {"swarm", written(t.swarm, "%.3f")},
        {"field", written(t.field, "%.3f")},
        {"output", written(t.output, "%.3f")},
        {"trail", written(t.trail, "%.3f")},
        {"learning", written(t.learning, "%.3f")}}},
      {"trail",
       {{"present", r.trail.present},
        {"probability", written(r.trail.probability, "%.4f")},
        {"answer_probability", written(r.trail.answer_probability, "%.4f")},
        {"curvature", written(r.trail.curvature, "%.6g")},
        {"centre", points(r.trail.centre)},
        {"left", points(r.trail.left)},
        {"right", points(r.trail.right)},
        {"median_left", points(r.trail.median_left)},
        {"median_right", points(r.trail.median_right)}}}};
  return row.dump();
}

}  // namespace trailswarm
