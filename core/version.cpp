#include <trailswarm/version.hpp>

namespace trailswarm {

std::string_view version() {
  return TRAILSWARM_VERSION_STRING;
}  // set by CMakeLists.txt

}  // namespace trailswarm
