// Scratch paths under the temporary folder, unique to this process, so that two test runs at
// the same time (two checkouts, or a local ctest beside a CI run) never share files.
#pragma once

#include <filesystem>
#include <string>

#include <unistd.h>

namespace trailswarm::testing_scratch {

inline std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

}  // namespace trailswarm::testing_scratch
