// Stateless element-wise kernels over planar float maps. Plain loops the compiler vectorises;
// each has one obvious scalar meaning so SIMD versions can be checked bit-exactly against it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/map.hpp"

namespace trailswarm::kernels {

// Grey level (b + g + r) / 3 and its square of n 8-bit BGR pixels (the trail model's texture).
void grey_and_square(const std::uint8_t* bgr, int n, float* grey, float* square);

// Largest r+g+b over n 8-bit BGR pixels (for Itti's colour floor, 0.1 * max I).
int max_channel_sum(const std::uint8_t* bgr, int n);

// Itti's intensity and opponent channels from one 8-bit BGR row of n pixels:
// I = (r+g+b)/3; where I > colour_floor, r,g,b are divided by I (else 0);
// RG = R - G and BY = B - Y with R,G,B,Y clamped at 0 (Itti et al. 1998).
void itti_channels(const std::uint8_t* bgr, int n, float colour_floor, float* intensity, float* rg,
                   float* by);

// out = |centre + sign * surround| (sign -1 for intensity, +1 for the opponent pairs, since
// (R-G)(c) - (G-R)(s) = RG(c) + RG(s)); lo and hi become the least and greatest of themselves
// and out, so that a map's rows give its extremes without a pass of their own.
void centre_surround(const float* centre, const float* surround, float sign, float* out, int n,
                     float& lo, float& hi);

// Scales the map to [0,1] in place; a constant map (spread under 1e-5) becomes all zeros.
void minmax_normalise(MapSpan map);
// The same, for a map whose least and greatest values lo and hi are known.
void rescale_to_unit(MapSpan map, float lo, float hi);

// max(0, max of map over columns [x0, x1] and rows [y0, y1]), inclusive and inside the map.
// Equal to a plain scan in any order, as max is exact (only the sign of a zero may differ).
float rectangle_max(MapView map, int x0, int x1, int y0, int y1);

// out[k] = window_mean of the creation window over rows [y0, y1] and columns [k - half_width,
// k + half_width] clipped to the map (receptive_field.hpp), for every column k, with the same
// sums in the same order. column_sums: scratch of map.width floats.
void window_means(MapView map, int y0, int y1, int half_width, float* column_sums, float* out);

// Itti's N(.) weight (1 - m)^2, m = mean of the local maxima (8-neighbourhood, value above
// threshold, a plateau counted once) other than the global maximum. The map must already be scaled
// to [0,1].
float itti_weight(MapView map, float threshold);

// dst += weight * src
void accumulate_scaled(MapView src, float weight, MapSpan dst);

// out = clamp(x, 0, 1)
void clamp01(MapView in, MapSpan out);

// out = a * x (used for P <- lambda F)
void scale(MapView in, float a, MapSpan out);

// out = 0.5 a + 0.5 b
void average(MapView a, MapView b, MapSpan out);

// Shi-Tomasi's corner response: score[i] = the smaller eigenvalue of the structure tensor
// (sum dx^2, sum dx dy, sum dy^2) over the 3x3 block around pixel i, each sum taken over rows
// 0, 1, 2 of dx and dy, then columns i - 1, i, i + 1 (readable); the eigenvalue is
// (xx + yy) / 2 - sqrt(((xx - yy) / 2)^2 + xy^2). Returns the largest score, at least 0.
float min_eigenvalue_row(const float* const dx[3], const float* const dy[3], int n, float* score);

// The trail model's four cue bytes of a map row of n pixels, interleaved (4 a pixel): bins[x];
// max(b, g, r) >> 5 of the row's BGR bytes; log_level of the grey level's local standard
// deviation sqrt(max(0, square[x] - grey[x]^2)); log_level of |dx| + |dy|, the central
// differences 0.5 (grey[x + 1] - grey[x - 1]) (the edge pixel repeated at either end) and
// 0.5 (below[x] - above[x]).
void trail_cue_row(const float* grey, const float* above, const float* below, const float* square,
                   const std::uint8_t* bgr, const std::uint8_t* bins, int n, std::uint8_t* cues);

// The i, in increasing order, where row[i] is above threshold and a local maximum of its 3x3
// neighbourhood (row[-1], row[n], above and below must be readable): at least equal to every
// neighbour, and with strict_before strictly above the four before it in raster order (Itti's:
// a plateau counts once). Writes them to found (n + kMaximaSlack ints) and returns how many.
inline constexpr int kMaximaSlack = 64;
int local_maxima_row(const float* above, const float* row, const float* below, int n,
                     float threshold, bool strict_before, std::int32_t* found);

// Dot products kept as kPartialSums partial sums, element k into partial k mod kPartialSums,
// then the partials added in order: the same operations on every target, whatever its vector
// width. n is a multiple of kPartialSums.
inline constexpr int kPartialSums = 16;
// a . b
float partial_dot(const float* a, const float* b, int n);
// A side x side window (side <= kPartialSums) of a plane sampled bilinearly, into `side` rows of
// kPartialSums floats, the lanes from side on 0: out[j kPartialSums + i] = (w[0] a[i] + w[1]
// a[i + 1]) + (w[2] b[i] + w[3] b[i + 1]), a = top_left + j stride, b = a + stride. Reads
// kPartialSums + 1 floats of side + 1 rows.
void bilinear_window(const float* top_left, std::ptrdiff_t stride, int side, const float w[4],
                     float* out);
// (t - u) . dx and (t - u) . dy, in one pass.
void partial_mismatch_dots(const float* t, const float* u, const float* dx, const float* dy, int n,
                           float& along_x, float& along_y);

// OpenCV's 8-bit BGR -> HSV (RGB2HSV_b): saturation s = round(255 diff / v) and hue h in [0, 180)
// from fixed-point reciprocals with 12 fractional bits (v = max(b, g, r), diff = v - min),
// binned: bin = min(hue_bins - 1, h hue_bins / 180) saturation_bins + s saturation_bins / 256.
inline constexpr int kHsvShift = 12;
int hsv_bin(const std::uint8_t* bgr, int hue_bins, int saturation_bins);
// hsv_bin of each of n BGR pixels.
void hsv_bin_row(const std::uint8_t* bgr, int n, int hue_bins, int saturation_bins,
                 std::uint8_t* bins);

// out[i] = table[index[i]]
void lookup(const std::uint8_t* index, const float* table, float* out, int n);

}  // namespace trailswarm::kernels
