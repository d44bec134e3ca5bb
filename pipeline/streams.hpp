// Several pipelined streams (cameras) in one process: each stream's nodes, as in run_stream
// (include/trailswarm/stream.hpp), all in one oneTBB flow graph, so that every stream's stages
// share the threads of one task arena (ThreadLimit bounds them all) and one stream's idle
// moments are filled with the others' work. Internal: trailswarm bench --streams.
#pragma once

#include <vector>

#include <trailswarm/stream.hpp>

namespace trailswarm {

struct StreamEnds {
  Detector* detector;
  NextFrame next;
  ResultCallback deliver;  // in this stream's frame order; other streams' calls may run at once
};

// Runs every stream until its next() returns false; returns the frames each processed. Each
// stream's results are those of its Detector::process() on the same frames. The first exception
// of any stream stops them all and is rethrown here.
std::vector<int> run_streams(const std::vector<StreamEnds>& streams,
                             const StreamOptions& options = {});

}  // namespace trailswarm
