// The public API of trailswarm in one include: the configuration, the detector and its results,
// the pipelined stream with its latest-frame grabber, the thread limit and the version. These
// headers, under <trailswarm/...>, are all that is installed; docs/api.md describes them.
#pragma once

#include <trailswarm/config.hpp>
#include <trailswarm/detector.hpp>
#include <trailswarm/stream.hpp>
#include <trailswarm/threads.hpp>
#include <trailswarm/types.hpp>
#include <trailswarm/version.hpp>
