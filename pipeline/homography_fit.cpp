// Stage C's homography fit: RANSAC over minimal four-pair samples, then least-squares (DLT)
// refits on the inliers, all on Hartley-normalised points.
#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

#include <Eigen/Dense>

#include "core/rng.hpp"
#include "pipeline/motion.hpp"

namespace trailswarm {
namespace {

// RANSAC: the probability of drawing one all-inlier sample, the iteration cap, and the seed of
// its Philox stream (its own, so it never repeats the swarm's draws).
constexpr double kConfidence = 0.995;
constexpr int kMaxRansacIterations = 2000;
constexpr std::uint64_t kRansacSeed = 0x6d6f74696f6eull;  // "motion"
// Sample triangles with a smaller area (normalised coordinates) are collinear.
constexpr double kCollinear = 1e-4;

// Hartley normalisation: centroid to the origin, mean distance from it sqrt(2).
struct HartleyNormalisation {
  cv::Point2d centre;
  double scale = 1;
  cv::Matx33d forward() const {
    return {scale, 0, -scale * centre.x, 0, scale, -scale * centre.y, 0, 0, 1};
  }
  cv::Matx33d inverse() const { return {1 / scale, 0, centre.x, 0, 1 / scale, centre.y, 0, 0, 1}; }
};

HartleyNormalisation normalise(std::span<const cv::Point2f> points, std::vector<cv::Point2d>& out) {
  HartleyNormalisation n;
  for (cv::Point2f p : points) n.centre += cv::Point2d(p);
  n.centre *= 1.0 / points.size();
  double distance = 0;
  for (cv::Point2f p : points) distance += cv::norm(cv::Point2d(p) - n.centre);
  distance /= points.size();
  if (distance > 1e-9) n.scale = std::sqrt(2.0) / distance;
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = (cv::Point2d(points[i]) - n.centre) * n.scale;
  return n;
}

double cross(cv::Point2d a, cv::Point2d b, cv::Point2d c) {
  return (b - a).cross(c - a);
}

// The homography through four pairs, h33 = 1 (the points are normalised, so h33 is far from 0
// for any plausible motion). False for a degenerate sample: three points collinear, or a triangle
// whose orientation flips (no camera motion mirrors the image).
bool minimal_homography(const cv::Point2d* from, const cv::Point2d* to,
                        const std::array<int, 4>& sample, cv::Matx33d& h) {
  constexpr int kTriangles[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& t : kTriangles) {
    const double a = cross(from[sample[t[0]]], from[sample[t[1]]], from[sample[t[2]]]);
    const double b = cross(to[sample[t[0]]], to[sample[t[1]]], to[sample[t[2]]]);
    if (std::fabs(a) < kCollinear || std::fabs(b) < kCollinear || (a > 0) != (b > 0)) return false;
  }
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d p = from[sample[k]], q = to[sample[k]];
    a.row(2 * k) << p.x, p.y, 1, 0, 0, 0, -q.x * p.x, -q.x * p.y;
    a.row(2 * k + 1) << 0, 0, 0, p.x, p.y, 1, -q.y * p.x, -q.y * p.y;
    b(2 * k) = q.x;
    b(2 * k + 1) = q.y;
  }
  const Eigen::Matrix<double, 8, 1> x = a.partialPivLu().solve(b);
  if (!x.allFinite()) return false;
  h = {x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1};
  return true;
}

// RANSAC iterations for `confidence` of one all-inlier sample at this inlier ratio.
int iterations_needed(int inliers, int count) {
  const double all_inliers = std::pow(static_cast<double>(inliers) / count, 4);
  if (all_inliers >= 1) return 1;
  const double needed = std::log(1 - kConfidence) / std::log(1 - all_inliers);
  return needed < kMaxRansacIterations ? static_cast<int>(std::ceil(needed)) : kMaxRansacIterations;
}

}  // namespace

int MotionEstimator::fit_homography(const std::vector<cv::Point2f>& from,
                                    const std::vector<cv::Point2f>& to, int pairs, double threshold,
                                    std::uint32_t sample_stream, cv::Matx33d& homography,
                                    std::vector<std::uint8_t>& inlier) {
  const std::size_t size = pairs;
  CV_Assert(size <= from.size() && size <= to.size() && size <= inlier.size() &&
            size <= normalised_from_.size());
  const int n = pairs;
  if (n < 4) return 0;
  // Everything below runs on normalised points (well conditioned); the threshold follows the
  // target points' scale.
  const HartleyNormalisation from_n = normalise(std::span(from).first(size), normalised_from_);
  const HartleyNormalisation to_n = normalise(std::span(to).first(size), normalised_to_);
  const double t = threshold * to_n.scale;

  RngStream rng(kRansacSeed, sample_stream, Feature::kIntensity, 0);
  cv::Matx33d best;
  int best_count = 0, iterations = kMaxRansacIterations;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    std::array<int, 4> sample;
    for (int k = 0; k < 4; ++k) do
        sample[k] = rng.below(n);
      while (std::find(sample.begin(), sample.begin() + k, sample[k]) != sample.begin() + k);
    cv::Matx33d h;
    if (!minimal_homography(normalised_from_.data(), normalised_to_.data(), sample, h)) continue;
    const int count = classify(h, n, t, inlier_);
    if (count > best_count) {
      best_count = count;
      best = h;
      iterations = std::min(iterations, iterations_needed(count, n));
    }
  }
  if (best_count < 4) return 0;
  // Least-squares refits on the inliers, kept while they do not lose inliers.
  best_count = classify(best, n, t, best_inlier_);
  for (int round = 0; round < 2; ++round) {
    const cv::Matx33d h = refit(n, best_inlier_);
    const int count = classify(h, n, t, inlier_);
    if (count < best_count) break;
    best = h;
    best_count = count;
    std::swap(inlier_, best_inlier_);
  }
  const cv::Matx33d h = to_n.inverse() * best * from_n.forward();
  if (!(std::fabs(h(2, 2)) > 1e-12)) return 0;
  homography = h * (1 / h(2, 2));
  std::copy_n(best_inlier_.begin(), n, inlier.begin());
  return best_count;
}

int MotionEstimator::classify(const cv::Matx33d& h, int count, double threshold,
                              std::vector<std::uint8_t>& inlier) const {
  int inliers = 0;
  for (int i = 0; i < count; ++i) {
    const cv::Point2d p = normalised_from_[i], q = normalised_to_[i];
    const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
    const double u = (h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w - q.x;
    const double v = (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w - q.y;
    inlier[i] = u * u + v * v <= threshold * threshold;  // false for w = 0 (NaN)
    inliers += inlier[i];
  }
  return inliers;
}

// Direct linear transform: the unit vector h minimising |A h| over the pairs' equations, the
// eigenvector of A^T A with the smallest eigenvalue.
cv::Matx33d MotionEstimator::refit(int count, const std::vector<std::uint8_t>& inlier) const {
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < count; ++i) {
    if (!inlier[i]) continue;
    const cv::Point2d p = normalised_from_[i], q = normalised_to_[i];
    Eigen::Matrix<double, 9, 1> a, b;
    a << p.x, p.y, 1, 0, 0, 0, -q.x * p.x, -q.x * p.y, -q.x;
    b << 0, 0, 0, p.x, p.y, 1, -q.y * p.x, -q.y * p.y, -q.y;
    normal.noalias() += a * a.transpose();
    normal.noalias() += b * b.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> solver(normal);
  const Eigen::Matrix<double, 9, 1> h = solver.eigenvectors().col(0);
  return {h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8)};
}

}  // namespace trailswarm
