#include "pipeline/blob.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace trailswarm {

BlobExtractor::BlobExtractor(int map_width, int map_height) {
  label_.resize(static_cast<std::size_t>(map_width) * map_height);
  stack_.reserve(label_.size());
}

Blob BlobExtractor::extract(const cv::Mat& field, float threshold, cv::Mat& mask) {
  const int w = field.cols, h = field.rows;
  std::fill(label_.begin(), label_.end(), 0);
  mask.create(field.size(), CV_8U);
  for (int y = 0; y < h; ++y) std::fill_n(mask.ptr<std::uint8_t>(y), w, 0);
  auto above = [&](int x, int y) { return field.at<float>(y, x) > threshold; };

  int best_label = 0, best_area = 0, next_label = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (label_[y * w + x] || !above(x, y)) continue;
      const int id = ++next_label;
      int area = 0;
      stack_.clear();
      stack_.push_back(y * w + x);
      label_[y * w + x] = id;
      while (!stack_.empty()) {
        const int p = stack_.back();
        stack_.pop_back();
        ++area;
        const int px = p % w, py = p / w;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = px + dx, ny = py + dy;
            if (nx < 0 || nx >= w || ny < 0 || ny >= h || label_[ny * w + nx] || !above(nx, ny))
              continue;
            label_[ny * w + nx] = id;
            stack_.push_back(ny * w + nx);
          }
      }
      if (area > best_area) {
        best_area = area;
        best_label = id;
      }
    }
  }

  Blob blob;
  if (!best_label) return blob;
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (label_[y * w + x] == best_label) {
        mask.at<std::uint8_t>(y, x) = 255;
        sx += x;
        sy += y;
        sxx += static_cast<double>(x) * x;
        syy += static_cast<double>(y) * y;
        sxy += static_cast<double>(x) * y;
      }
  blob.found = true;
  blob.area = best_area;
  blob.cx = sx / best_area;
  blob.cy = sy / best_area;
  blob.mu20 = sxx / best_area - blob.cx * blob.cx;
  blob.mu02 = syy / best_area - blob.cy * blob.cy;
  blob.mu11 = sxy / best_area - blob.cx * blob.cy;
  return blob;
}

int BlobExtractor::grow(const cv::Mat& field, float threshold, const cv::Mat& seed,
                        cv::Mat& region) {
  const int w = field.cols, h = field.rows;
  region.create(field.size(), CV_8U);
  stack_.clear();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = seed.ptr<std::uint8_t>(y);
    std::uint8_t* r = region.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      r[x] = s[x] ? 255 : 0;
      if (s[x]) stack_.push_back(y * w + x);
    }
  }
  int area = static_cast<int>(stack_.size());
  while (!stack_.empty()) {
    const int p = stack_.back();
    stack_.pop_back();
    const int px = p % w, py = p / w;
    for (int ny = std::max(0, py - 1); ny <= std::min(h - 1, py + 1); ++ny)
      for (int nx = std::max(0, px - 1); nx <= std::min(w - 1, px + 1); ++nx) {
        std::uint8_t& r = region.at<std::uint8_t>(ny, nx);
        if (r || !(field.at<float>(ny, nx) > threshold)) continue;
        r = 255;
        ++area;
        stack_.push_back(ny * w + nx);
      }
  }
  return area;
}

void scale_mask_nearest(const cv::Mat& mask, cv::Mat& out, cv::Size size) {
  CV_Assert(mask.type() == CV_8UC1);
  out.create(size, CV_8U);
  // Output pixel (x, y) takes source (x * cols / width, y * rows / height), rounded down. The
  // column is stepped incrementally (no division per pixel), and an output row whose source row
  // is the previous row's is a copy of it.
  int previous_source_row = -1;
  for (int y = 0; y < size.height; ++y) {
    const int source_row = static_cast<int>(static_cast<std::int64_t>(y) * mask.rows / size.height);
    std::uint8_t* dst = out.ptr<std::uint8_t>(y);
    if (source_row == previous_source_row) {
      std::copy_n(out.ptr<std::uint8_t>(y - 1), size.width, dst);
      continue;
    }
    previous_source_row = source_row;
    const std::uint8_t* src = mask.ptr<std::uint8_t>(source_row);
    int column = 0, remainder = 0;  // x * cols = column * width + remainder
    for (int x = 0; x < size.width; ++x) {
      dst[x] = src[column];
      for (remainder += mask.cols; remainder >= size.width; remainder -= size.width) ++column;
    }
  }
}

double blob_orientation_deg(const Blob& blob, double sx, double sy) {
  const double mu20 = sx * sx * blob.mu20, mu02 = sy * sy * blob.mu02, mu11 = sx * sy * blob.mu11;
  const double theta = 0.5 * std::atan2(2 * mu11, mu20 - mu02);  // major axis from +x, y down
  double dx = std::cos(theta), dy = std::sin(theta);
  if (dy > 0 || (dy == 0 && dx < 0)) {  // point the axis up the image
    dx = -dx;
    dy = -dy;
  }
  double degrees = std::atan2(dx, -dy) * 180.0 / std::numbers::pi;
  if (degrees <= -90) degrees += 180;
  return degrees;
}

std::optional<double> trail_heading_deg(const cv::Mat& mask, double sx, double sy) {
  CV_Assert(mask.type() == CV_8UC1);
  // Sums over the window's rows with mask pixels of y, x (the row's mean column), y^2 and x y.
  double n = 0, sum_y = 0, sum_x = 0, sum_yy = 0, sum_xy = 0;
  for (int y = heading_window_first_row(mask.rows); y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    double columns = 0, count = 0;
    for (int x = 0; x < mask.cols; ++x)
      if (row[x]) {
        columns += x;
        ++count;
      }
    if (count == 0) continue;
    const double mean_x = columns / count;
    n += 1;
    sum_y += y;
    sum_x += mean_x;
    sum_yy += static_cast<double>(y) * y;
    sum_xy += mean_x * y;
  }
  if (n < 5) return std::nullopt;
  const double slope = (n * sum_xy - sum_x * sum_y) / (n * sum_yy - sum_y * sum_y);  // dx / dy
  return std::atan(-slope * sx / sy) * 180.0 / std::numbers::pi;
}

double centreline_curvature(const std::vector<cv::Point2f>& points) {
  if (points.size() < 3) return 0;
  // Normal equations of x = a + b u + c u^2 in u = y - y0 (the first point at u = 0).
  const double y0 = points.front().y;
  cv::Matx33d normal = cv::Matx33d::zeros();
  cv::Vec3d rhs(0, 0, 0);
  for (const cv::Point2f& p : points) {
    const double u = p.y - y0;
    const cv::Vec3d basis(1, u, u * u);
    normal += basis * basis.t();
    rhs += basis * static_cast<double>(p.x);
  }
  if (std::fabs(cv::determinant(normal)) < 1e-9) return 0;  // fewer than 3 distinct rows
  const cv::Vec3d coefficients = normal.solve(rhs, cv::DECOMP_LU);
  const double b = coefficients[1], c = coefficients[2];
  // Going up the image y decreases: x'' in -y equals x'' in y, so c > 0 bends to the right.
  return 2 * c / std::pow(1 + b * b, 1.5);
}

}  // namespace trailswarm
