// Linked into every test executable. Under ThreadSanitizer OpenCV runs serially: libopencv_core
// is not instrumented and waits for its parallel_for_ jobs in oneTBB header code compiled into
// it, so TSan cannot see those hand-overs and reports the stack memory they used as a race once
// the test thread reuses it. Our own tasks, flow graph and parallel_invoke stay parallel; they
// are what the TSan stage checks.
#if defined(__SANITIZE_THREAD__)
#include <opencv2/core/utility.hpp>

namespace {
const bool opencv_serial = (cv::setNumThreads(0), true);
}  // namespace
#endif
