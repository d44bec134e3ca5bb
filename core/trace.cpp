#include "core/trace.hpp"

#include <fstream>
#include <functional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/staged_file.hpp"

namespace trailswarm {

Trace::Trace(std::size_t reserve_spans) {
  spans_.reserve(reserve_spans);
}

void Trace::span(const char* name, int frame, Clock::time_point start, Clock::time_point end) {
  static thread_local const std::uint32_t thread = static_cast<std::uint32_t>(
      std::hash<std::thread::id>{}(std::this_thread::get_id()) & 0xffffff);
  const auto ns = [this](Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t - origin_).count();
  };
  const std::lock_guard lock(mutex_);
  spans_.push_back({name, frame, thread, ns(start), ns(end)});
}

std::size_t Trace::size() const {
  const std::lock_guard lock(mutex_);
  return spans_.size();
}

void Trace::write_json(const std::string& path) const {
  nlohmann::json events = nlohmann::json::array();
  {
    const std::lock_guard lock(mutex_);
    for (const Span& s : spans_)
      events.push_back({{"name", s.name},
                        {"cat", "stage"},
                        {"ph", "X"},
                        {"pid", 1},
                        {"tid", s.thread},
                        {"ts", s.start_ns / 1000.0},
                        {"dur", (s.end_ns - s.start_ns) / 1000.0},
                        {"args", {{"frame", s.frame}}}});
  }
  StagedFile file(path);
  std::ofstream out(file.partial());
  if (!out) throw std::runtime_error("cannot write trace '" + file.partial().string() + "'");
  out << nlohmann::json{{"displayTimeUnit", "ms"}, {"traceEvents", std::move(events)}}.dump()
      << "\n";
  out.close();
  if (!out) throw std::runtime_error("writing trace '" + file.partial().string() + "' failed");
  file.commit();
}

}  // namespace trailswarm
