// Ctrl-C for a run: the first SIGINT asks it to stop after the current frame, so every output
// is complete; a second one terminates at once.
#pragma once

#include <signal.h>

namespace trailswarm {

// While alive, the first SIGINT sets requested(); SA_RESETHAND restores the default action, so
// a second one kills the process.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  bool requested() const;

 private:
  struct sigaction previous_ {};
};

}  // namespace trailswarm
