// The public API of trailswarm in one include: the configuration, the detector and its results,
// and the thread limit. Installed as <trailswarm/trailswarm.hpp>; the headers it includes keep the
// source layout under include/trailswarm/ (core/, pipeline/, kernels/).
#pragma once

#include "core/config.hpp"
#include "core/threads.hpp"
#include "core/types.hpp"
#include "pipeline/detector.hpp"
