// The version of the trailswarm library, from the one version in CMakeLists.txt.
#pragma once

#include <string_view>

namespace trailswarm {

// The release ("0.1.0"), followed by "+g" and the first 12 hex digits of the git commit when the
// library was built from a git checkout ("0.1.0+g1a2b3c4d5e6f"); `trailswarm --version` and the
// Python module's __version__ report the same string.
std::string_view version();

}  // namespace trailswarm
