#include <trailswarm/stream.hpp>

#include <exception>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <tbb/flow_graph.h>

#include "pipeline/detector.hpp"

namespace trailswarm {
namespace {

struct Slot {
  cv::Mat frame;
  PreparedFrame prepared;
  int sequence = 0;  // frame number in this stream: the key that joins a frame's three steps
};

}  // namespace

int run_stream(Detector& detector, const NextFrame& next, const ResultCallback& deliver,
               const StreamOptions& options) {
  if (options.max_in_flight < 1)
    throw std::invalid_argument("run_stream: max_in_flight must be at least 1");
  DetectorAccess::Stages& stages = DetectorAccess::stages(detector);
  namespace flow = tbb::flow;
  // The input node may hold one frame beyond the limiter.
  std::vector<std::unique_ptr<Slot>> slots;
  std::vector<Slot*> free;
  for (int i = 0; i <= options.max_in_flight; ++i) {
    slots.push_back(std::make_unique<Slot>());
    free.push_back(slots.back().get());
  }
  std::mutex mutex;  // guards free and error
  std::exception_ptr error;
  std::atomic<bool> failed = false;
  auto record = [&](std::exception_ptr e) {
    const std::lock_guard lock(mutex);
    if (!error) error = e;
    failed = true;
  };
  int frames = 0;

  flow::graph graph;
  flow::input_node<Slot*> input(graph, [&](tbb::flow_control& control) -> Slot* {
    Slot* slot = nullptr;
    {
      const std::lock_guard lock(mutex);
      slot = free.back();
      free.pop_back();
    }
    try {
      if (!failed && next(slot->frame)) {
        slot->sequence = frames++;
        return slot;
      }
    } catch (...) {
      record(std::current_exception());
    }
    control.stop();
    return nullptr;
  });
  flow::limiter_node<Slot*> limiter(graph, options.max_in_flight);
  // Runs body(slot) unless the stream has failed, recording what it throws.
  auto guarded = [&](auto body) {
    return [&, body](Slot* slot) {
      try {
        if (!failed) body(slot);
      } catch (...) {
        record(std::current_exception());
      }
      return slot;
    };
  };
  flow::function_node<Slot*, Slot*> prepare_input(
      graph, flow::serial,
      guarded([&](Slot* slot) { stages.prepare_input(slot->frame, slot->prepared); }));
  using Step = DetectorAccess::Stages::PrepareStep;
  auto step_node = [&](Step step) {
    return flow::function_node<Slot*, Slot*>(graph, flow::serial, guarded([&, step](Slot* slot) {
                                               stages.prepare_step(step, slot->prepared);
                                             }));
  };
  flow::function_node<Slot*, Slot*> conspicuity = step_node(Step::kConspicuity);
  flow::function_node<Slot*, Slot*> appearance = step_node(Step::kAppearance);
  flow::function_node<Slot*, Slot*> motion = step_node(Step::kMotion);
  auto key = [](Slot* slot) { return slot->sequence; };
  flow::join_node<std::tuple<Slot*, Slot*, Slot*>, flow::key_matching<int>> prepared(graph, key,
                                                                                     key, key);
  flow::function_node<std::tuple<Slot*, Slot*, Slot*>, flow::continue_msg> finish(
      graph, flow::serial, [&](const std::tuple<Slot*, Slot*, Slot*>& steps) {
        Slot* slot = std::get<0>(steps);
        guarded([&](Slot* s) { deliver(stages.finish(s->prepared), s->frame); })(slot);
        const std::lock_guard lock(mutex);
        free.push_back(slot);
        return flow::continue_msg();
      });
  flow::make_edge(input, limiter);
  flow::make_edge(limiter, prepare_input);
  flow::make_edge(prepare_input, conspicuity);
  flow::make_edge(prepare_input, appearance);
  flow::make_edge(prepare_input, motion);
  flow::make_edge(conspicuity, flow::input_port<0>(prepared));
  flow::make_edge(appearance, flow::input_port<1>(prepared));
  flow::make_edge(motion, flow::input_port<2>(prepared));
  flow::make_edge(prepared, finish);
  flow::make_edge(finish, limiter.decrementer());
  input.activate();
  graph.wait_for_all();
  if (error) std::rethrow_exception(error);
  return frames;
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
