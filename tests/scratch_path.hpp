// Scratch paths under the temporary folder, unique to this process, so that two test runs at
// the same time (two checkouts, or a local ctest beside a CI run) never share files.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace trailswarm::testing_scratch {

inline std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

// A scratch file, removed when it goes out of scope (also when an assertion ends the test).
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) : path_(scratch_path(name)) {}
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  std::string string() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace trailswarm::testing_scratch
