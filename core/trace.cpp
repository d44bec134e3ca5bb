#include "core/trace.hpp"

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <thread>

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
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    if (!out) throw std::runtime_error("cannot write trace '" + partial + "'");
    out << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n";
    const std::lock_guard lock(mutex_);
    char line[256];
    for (std::size_t i = 0; i < spans_.size(); ++i) {
      const Span& s = spans_[i];
      std::snprintf(line, sizeof line,
                    "%s{\"name\":\"%s\",\"cat\":\"stage\",\"ph\":\"X\",\"pid\":1,\"tid\":%u,"
                    "\"ts\":%.3f,\"dur\":%.3f,\"args\":{\"frame\":%d}}\n",
                    i ? "," : "", s.name, s.thread, s.start_ns / 1000.0,
                    (s.end_ns - s.start_ns) / 1000.0, s.frame);
      out << line;
    }
    out << "]}\n";
    if (!out) throw std::runtime_error("writing trace '" + partial + "' failed");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
}

}  // namespace trailswarm
