#include "tools/interrupt.hpp"

#include <csignal>

namespace trailswarm {
namespace {

volatile std::sig_atomic_t interrupt_requested = 0;
extern "C" void on_interrupt(int) {
  interrupt_requested = 1;
}

}  // namespace

InterruptScope::InterruptScope() {
  interrupt_requested = 0;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &previous_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previous_, nullptr);
}

bool InterruptScope::requested() const {
  return interrupt_requested != 0;
}

}  // namespace trailswarm
