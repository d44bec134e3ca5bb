#include <trailswarm/stream.hpp>

#include <algorithm>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <tbb/flow_graph.h>

#include "pipeline/detector.hpp"
#include "pipeline/streams.hpp"

namespace trailswarm {
namespace {

namespace flow = tbb::flow;

struct Slot {
  cv::Mat frame;
  PreparedFrame prepared;
  int sequence = 0;  // frame number in this stream: the key that joins a frame's three steps
};

// The first exception of any stream in the graph; once recorded, every stream stops.
struct Failure {
  std::mutex mutex;
  std::exception_ptr error;
  std::atomic<bool> failed = false;
  void record(std::exception_ptr e) {
    const std::lock_guard lock(mutex);
    if (!error) error = e;
    failed = true;
  }
  // A node body that runs body(slot) unless a stream has failed, recording what it throws.
  template <typename Body>
  auto guarded(Body body) {
    return [this, body](Slot* slot) {
      try {
        if (!failed) body(slot);
      } catch (...) {
        record(std::current_exception());
      }
      return slot;
    };
  }
};

using Limiter = flow::limiter_node<Slot*>;

// Keeps the streams of a graph within max_in_flight frames of each other: each stream's limiter
// lets one more frame in whenever the slowest running stream has finished one more (with one
// stream, whenever it has finished one: a plain limiter). Unchecked, the scheduler, which runs
// the newest task first, would keep to the stream whose frame it has just finished and leave the
// others waiting.
class Lockstep {
 public:
  explicit Lockstep(int streams) : finished_(streams, 0), running_(streams, true) {}
  void add(Limiter& limiter) { limiters_.push_back(&limiter); }
  void finished(int stream) {
    update([&] { ++finished_[stream]; });
  }
  void ended(int stream) {
    update([&] { running_[stream] = false; });
  }

 private:
  template <typename Change>
  void update(Change change) {
    int releases = 0;
    {
      const std::lock_guard lock(mutex_);
      change();
      int slowest = std::numeric_limits<int>::max();
      for (std::size_t s = 0; s < finished_.size(); ++s)
        if (running_[s]) slowest = std::min(slowest, finished_[s]);
      if (slowest != std::numeric_limits<int>::max() && slowest > released_) {
        releases = slowest - released_;
        released_ = slowest;
      }
    }
    for (int i = 0; i < releases; ++i)
      for (Limiter* limiter : limiters_) limiter->decrementer().try_put(flow::continue_msg());
  }

  std::mutex mutex_;
  std::vector<int> finished_;  // frames each stream has finished
  std::vector<bool> running_;  // its input has not ended
  int released_ = 0;           // frames every limiter has been released for
  std::vector<Limiter*> limiters_;
};

// One stream's nodes in a graph:
//   input -> limiter -> prepare_input -+-> conspicuity -+-> join -> finish -> lockstep
//                                      +-> appearance --+
//                                      +-> motion ------+
class StreamNodes {
 public:
  using Step = DetectorAccess::Stages::PrepareStep;
  using Steps = std::tuple<Slot*, Slot*, Slot*>;

  StreamNodes(flow::graph& graph, Failure& failure, Lockstep& lockstep, int index,
              const StreamEnds& ends, int max_in_flight)
      : stages_(DetectorAccess::stages(*ends.detector)),
        ends_(ends),
        failure_(failure),
        lockstep_(lockstep),
        index_(index),
        input_(graph, [this](tbb::flow_control& control) { return take_frame(control); }),
        limiter_(graph, max_in_flight),
        prepare_input_(graph, flow::serial, failure_.guarded([this](Slot* slot) {
          stages_.prepare_input(slot->frame, slot->prepared);
        })),
        conspicuity_(step_node(graph, Step::kConspicuity)),
        appearance_(step_node(graph, Step::kAppearance)),
        motion_(step_node(graph, Step::kMotion)),
        prepared_(graph, sequence_of, sequence_of, sequence_of),
        finish_(graph, flow::serial, [this](const Steps& steps) { return finish(steps); }) {
    // The input node may hold one frame beyond the limiter.
    for (int i = 0; i <= max_in_flight; ++i) {
      slots_.push_back(std::make_unique<Slot>());
      free_.push_back(slots_.back().get());
    }
    flow::make_edge(input_, limiter_);
    flow::make_edge(limiter_, prepare_input_);
    for (auto* step : {&conspicuity_, &appearance_, &motion_})
      flow::make_edge(prepare_input_, *step);
    flow::make_edge(conspicuity_, flow::input_port<0>(prepared_));
    flow::make_edge(appearance_, flow::input_port<1>(prepared_));
    flow::make_edge(motion_, flow::input_port<2>(prepared_));
    flow::make_edge(prepared_, finish_);
    lockstep.add(limiter_);
  }

  void activate() { input_.activate(); }
  int frames() const { return frames_; }

 private:
  using StepNode = flow::function_node<Slot*, Slot*>;

  Slot* take_frame(tbb::flow_control& control) {
    Slot* slot = nullptr;
    {
      const std::lock_guard lock(free_mutex_);
      slot = free_.back();
      free_.pop_back();
    }
    try {
      if (!failure_.failed && ends_.next(slot->frame)) {
        slot->sequence = frames_++;
        return slot;
      }
    } catch (...) {
      failure_.record(std::current_exception());
    }
    lockstep_.ended(index_);
    control.stop();
    return nullptr;
  }

  StepNode step_node(flow::graph& graph, Step step) {
    return StepNode(graph, flow::serial, failure_.guarded([this, step](Slot* slot) {
      stages_.prepare_step(step, slot->prepared);
    }));
  }

  flow::continue_msg finish(const Steps& steps) {
    failure_.guarded([this](Slot* slot) {
      ends_.deliver(stages_.finish(slot->prepared), slot->frame);
    })(std::get<0>(steps));
    {
      const std::lock_guard lock(free_mutex_);
      free_.push_back(std::get<0>(steps));
    }
    lockstep_.finished(index_);
    return flow::continue_msg();
  }

  static int sequence_of(Slot* slot) { return slot->sequence; }

  DetectorAccess::Stages& stages_;
  const StreamEnds& ends_;
  Failure& failure_;
  Lockstep& lockstep_;
  int index_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<Slot*> free_;
  std::mutex free_mutex_;
  int frames_ = 0;
  flow::input_node<Slot*> input_;
  flow::limiter_node<Slot*> limiter_;
  StepNode prepare_input_, conspicuity_, appearance_, motion_;
  flow::join_node<Steps, flow::key_matching<int>> prepared_;
  flow::function_node<Steps, flow::continue_msg> finish_;
};

}  // namespace

std::vector<int> run_streams(const std::vector<StreamEnds>& streams, const StreamOptions& options) {
  if (options.max_in_flight < 1)
    throw std::invalid_argument("run_stream: max_in_flight must be at least 1");
  Failure failure;
  Lockstep lockstep(static_cast<int>(streams.size()));
  flow::graph graph;
  std::vector<std::unique_ptr<StreamNodes>> nodes;
  for (const StreamEnds& ends : streams)
    nodes.push_back(std::make_unique<StreamNodes>(
        graph, failure, lockstep, static_cast<int>(nodes.size()), ends, options.max_in_flight));
  for (auto& n : nodes) n->activate();
  graph.wait_for_all();
  if (failure.error) std::rethrow_exception(failure.error);
  std::vector<int> frames;
  for (const auto& n : nodes) frames.push_back(n->frames());
  return frames;
}

int run_stream(Detector& detector, const NextFrame& next, const ResultCallback& deliver,
               const StreamOptions& options) {
  return run_streams({{&detector, next, deliver}}, options).front();
}

LatestFrameGrabber::LatestFrameGrabber(NextFrame grab)
    : grab_(std::move(grab)), thread_([this] { grab_loop(); }) {}

LatestFrameGrabber::~LatestFrameGrabber() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  thread_.join();
}

void LatestFrameGrabber::grab_loop() {
  for (;;) {
    bool got = false;
    try {
      got = grab_(grabbing_);
    } catch (...) {
      const std::lock_guard lock(mutex_);
      error_ = std::current_exception();
    }
    {
      const std::lock_guard lock(mutex_);
      if (!got || stopping_) {
        ended_ = true;
        fresh_.notify_all();
        return;
      }
      ++grabbed_;
      if (have_frame_) ++dropped_;  // nobody took the previous one: it is stale now
      cv::swap(latest_, grabbing_);
      have_frame_ = true;
    }
    fresh_.notify_all();
  }
}

bool LatestFrameGrabber::next(cv::Mat& bgr) {
  std::unique_lock lock(mutex_);
  fresh_.wait(lock, [this] { return have_frame_ || ended_; });
  if (error_) std::rethrow_exception(error_);
  if (!have_frame_) return false;
  latest_.copyTo(bgr);
  have_frame_ = false;
  return true;
}

}  // namespace trailswarm
