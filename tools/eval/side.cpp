#include "tools/eval/side.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tools/eval/dataset.hpp"

namespace trailswarm::eval {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // an empty last cell
  return cells;
}

std::vector<std::string> lowercase_words(const std::string& text) {
  std::vector<std::string> words(1);
  for (const char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c)))
      words.back() += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!words.back().empty())
      words.emplace_back();
  }
  if (words.back().empty()) words.pop_back();
  return words;
}

// A name label (left, center, centre or right; "" none).
std::optional<Side> name_label(const std::string& text) {
  const std::vector<std::string> words = lowercase_words(text);
  if (words.empty()) return std::nullopt;
  if (words.size() == 1 && words[0] == "left") return Side::kLeft;
  if (words.size() == 1 && words[0] == "right") return Side::kRight;
  if (words.size() == 1 && (words[0] == "center" || words[0] == "centre")) return Side::kCentre;
  throw std::invalid_argument("a name label is left, center or right, not '" + text + "'");
}

Side mirrored(Side side) {
  return side == Side::kLeft ? Side::kRight : side == Side::kRight ? Side::kLeft : Side::kCentre;
}

std::string place(Side side) {
  return side == Side::kCentre ? "in the centre" : std::string("on the ") + side_name(side);
}

}  // namespace

const char* side_name(Side side) {
  switch (side) {
    case Side::kLeft:
      return "left";
    case Side::kCentre:
      return "centre";
    case Side::kRight:
      return "right";
  }
  return "?";
}

float near_position(const std::vector<cv::Point2f>& centre, cv::Size frame,
                    const cv::Matx33d* to_still) {
  double sum = 0;
  int points = 0;
  for (const cv::Point2f& p : centre) {
    if (p.y < kNearRows * frame.height) continue;
    if (to_still) {
      const cv::Vec3d q = *to_still * cv::Vec3d(p.x, p.y, 1);
      sum += q[0] / q[2];
    } else {
      sum += p.x / frame.width;
    }
    ++points;
  }
  return points ? static_cast<float>(sum / points) : NAN;
}

std::optional<Side> side_at(float near_position) {
  if (std::isnan(near_position)) return std::nullopt;
  if (near_position < 0.5 - kCentreHalfWidth) return Side::kLeft;
  if (near_position > 0.5 + kCentreHalfWidth) return Side::kRight;
  return Side::kCentre;
}

std::vector<cv::Point2f> region_centreline(const cv::Mat& region) {
  std::vector<cv::Point2f> centre;
  for (int y = region.rows - 1; y >= 0; --y) {
    const std::uint8_t* row = region.ptr<std::uint8_t>(y);
    double sum = 0;
    int pixels = 0;
    for (int x = 0; x < region.cols; ++x)
      if (row[x]) {
        sum += x;
        ++pixels;
      }
    if (pixels) centre.emplace_back(static_cast<float>(sum / pixels), static_cast<float>(y));
  }
  return centre;
}

Side side_seen_by_eye(const std::string& phrase) {
  const std::vector<std::string> words = lowercase_words(phrase);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w == "left" || w == "right") {
      if (i > 0 && words[i - 1] == "slightly") return Side::kCentre;
      return w == "left" ? Side::kLeft : Side::kRight;
    }
    if (w == "centre" || w == "center" || w == "centred" || w == "centered" || w == "middle")
      return Side::kCentre;
  }
  throw std::invalid_argument("no side (left, right or centre) in '" + phrase + "'");
}

std::vector<SideLabel> read_side_labels(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line))
    throw DatasetError("cannot read the labels '" + csv.string() + "'");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split_csv_line(line);
  const auto column = [&](const char* name) -> std::optional<std::size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
  };
  const auto file = column("file"), seen = column("trail_position_seen_by_eye");
  if (!file || !seen)
    throw DatasetError(csv.string() +
                       ": needs the columns file and trail_position_seen_by_eye, header '" + line +
                       "'");
  const auto rotation = column("rotation_label_from_name"),
             translation = column("translation_label_from_name");
  std::vector<SideLabel> labels;
  std::set<std::string> files;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = csv.string() + " line " + std::to_string(number) + ": ";
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size())
      throw DatasetError(where + std::to_string(cells.size()) + " cells for " +
                         std::to_string(header.size()) + " columns in '" + line + "'");
    SideLabel label{cells[*file]};
    if (label.file.empty()) throw DatasetError(where + "no file name");
    if (!files.insert(label.file).second)
      throw DatasetError(where + "'" + label.file + "' is labelled twice");
    try {
      label.side = side_seen_by_eye(cells[*seen]);
      if (const std::optional<Side> rotated = name_label(rotation ? cells[*rotation] : "");
          rotated && label.side != mirrored(*rotated))
        throw std::invalid_argument("the rotation (" + cells[*rotation] + ") puts the trail " +
                                    place(mirrored(*rotated)) + ", not '" + cells[*seen] + "'");
      if (const std::optional<Side> moved = name_label(translation ? cells[*translation] : "");
          moved && *moved != Side::kCentre && label.side == *moved)
        throw std::invalid_argument("the translation (" + cells[*translation] +
                                    ") puts the trail " + place(mirrored(*moved)) +
                                    " or in the centre, not '" + cells[*seen] + "'");
    } catch (const std::invalid_argument& e) {
      throw DatasetError(where + e.what());
    }
    labels.push_back(label);
  }
  if (labels.empty()) throw DatasetError(csv.string() + ": no labelled image");
  return labels;
}

}  // namespace trailswarm::eval
