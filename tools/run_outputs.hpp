// The outputs of one run, staged: each is written under a temporary name (StagedFile) and all are
// renamed into place together once the run completes, so a failed run leaves no result behind,
// not even a half-written one.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/staged_file.hpp"

namespace trailswarm {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunOutputs {
 public:
  explicit RunOutputs(bool force) : force_(force) {}
  // Refuses (unless force) to replace an existing result; creates the folder. Returns the
  // partial name to write.
  std::filesystem::path add(const std::filesystem::path& path);
  // Renames every partial file that was written (no video without a frame) to its final name.
  void commit();

 private:
  bool force_;
  std::vector<StagedFile> files_;
};

// A text output opened for writing and closed with its errors checked (OutputError).
std::ofstream open_text(const std::filesystem::path& path);
void close_text(std::ofstream& out, const std::filesystem::path& path);

}  // namespace trailswarm
