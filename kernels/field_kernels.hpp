// Kernels of the dynamic neural field (spec section 5): Gaussian taps, a separable convolution
// with zero padding (cells outside the map have no activity) and the explicit Euler step.
#pragma once

#include <vector>

#include "core/map.hpp"

namespace trailswarm::kernels {

// Normalised Gaussian taps (sum 1), radius ceil(3 sigma).
std::vector<float> gaussian_taps(float sigma);

// out = taps (x) taps * in, zero outside the map. scratch: same size as in.
void separable_convolve(MapView in, const std::vector<float>& taps, MapSpan scratch, MapSpan out);

// u += dt * (-u + coupling * (ke * excitation - ki * inhibition) + g * s + h_rest)
struct EulerCoefficients {
  float dt, coupling, gain_excitation, gain_inhibition, input_gain, resting_level;
};
void euler_step(MapSpan u, MapView excitation, MapView inhibition, MapView s,
                const EulerCoefficients& k);

}  // namespace trailswarm::kernels
