// Chrome trace-event recording (opens in Perfetto or chrome://tracing): one complete event
// ("ph":"X") per stage per frame, on the thread that ran it. Thread-safe; spans go into a
// buffer reserved up front so recording does not allocate in steady state.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace trailswarm {

class Trace {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Trace(std::size_t reserve_spans = 1 << 16);

  // name must outlive the trace (a string literal).
  void span(const char* name, int frame, Clock::time_point start, Clock::time_point end);
  // Writes the trace-event JSON; throws std::runtime_error if the file cannot be written.
  void write_json(const std::string& path) const;
  std::size_t size() const;

 private:
  struct Span {
    const char* name;
    int frame;
    std::uint32_t thread;
    std::int64_t start_ns, end_ns;
  };
  Clock::time_point origin_ = Clock::now();
  mutable std::mutex mutex_;
  std::vector<Span> spans_;
};

}  // namespace trailswarm
