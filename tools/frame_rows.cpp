#include "tools/frame_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
  // The number as printf writes it (the CSV's decimals, the homography's 9 significant digits);
  // one that is not finite becomes null (nlohmann writes it so).
  auto written = [](double value, const char* format) {
    if (!std::isfinite(value)) return value;
    char text[512];  // the largest double with 6 decimals fits
    std::snprintf(text, sizeof text, format, value);
    return std::strtod(text, nullptr);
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
        {"learning", written(t.learning, "%.3f")}}}};
  return row.dump();
}

}  // namespace trailswarm
