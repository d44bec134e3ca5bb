#include "tools/frame_rows.hpp"

#include <algorithm>
#include <cstdio>

namespace trailswarm {
namespace {

// heading_deg with 3 decimals, or `none` without a heading.
std::string heading_text(const FrameResult& r, const char* none) {
  if (!r.heading_deg) return none;
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *r.heading_deg);
  return text;
}

}  // namespace

std::string csv_header() {
  return "frame,found,cx,cy,orientation_deg,area_px,max_activation,motion_ok,learned,region_px,"
         "heading_deg,confidence,ms_total,"
         "ms_conspicuity,ms_appearance,ms_motion,ms_swarm,ms_field,ms_output,ms_learning";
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
  return line;
}

std::string without_timing(const std::string& csv_line) {
  static const std::string header = csv_header();
  static const auto kTimingColumn =
      std::count(header.begin(), header.begin() + header.find(",ms_total"), ',') + 1;
  std::size_t at = 0;
  for (int comma = 0; comma < kTimingColumn; ++comma) {
    at = csv_line.find(',', at);
    if (at == std::string::npos) return csv_line;
    ++at;
  }
  return csv_line.substr(0, at);
}

std::string json_row(const FrameResult& r) {
  auto boolean = [](bool b) { return b ? "true" : "false"; };
  const cv::Matx33d& h = r.homography;
  const StageTimes& t = r.times;
  char line[1024];
  std::snprintf(line, sizeof line,
                "{\"frame\":%d,\"found\":%s,\"cx\":%.3f,\"cy\":%.3f,\"orientation_deg\":%.3f,"
                "\"area_px\":%.1f,\"max_activation\":%.6f,\"motion_ok\":%s,\"learned\":%s,"
                "\"region_px\":%.1f,\"heading_deg\":%s,\"confidence\":%.4f,\"homography\":[%.9g,%."
                "9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g],"
                "\"ms\":{\"total\":%.3f,\"conspicuity\":%.3f,\"appearance\":%.3f,\"motion\":%.3f,"
                "\"swarm\":%.3f,\"field\":%.3f,\"output\":%.3f,\"learning\":%.3f}}",
                r.frame_index, boolean(r.found), r.centroid_input.x, r.centroid_input.y,
                r.orientation_deg, r.area_input_px, r.max_activation, boolean(r.motion_ok),
                boolean(r.learned), r.region_area_input_px, heading_text(r, "null").c_str(),
                r.confidence, h(0, 0), h(0, 1), h(0, 2), h(1, 0), h(1, 1), h(1, 2), h(2, 0),
                h(2, 1), h(2, 2), t.total, t.conspicuity, t.appearance, t.motion, t.swarm, t.field,
                t.output, t.learning);
  return line;
}

}  // namespace trailswarm
