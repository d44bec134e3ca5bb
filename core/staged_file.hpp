// A file written under a temporary name beside its final one, <stem>.partial<ext>, and renamed
// into place once complete: a reader never sees a half-written file, and a failed write leaves
// none behind. The one way the engine and the command line write their outputs.
#pragma once

#include <filesystem>

namespace trailswarm {

class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path path);
  // Removes the partial file unless commit() ran (an error or exception ended the write).
  ~StagedFile();
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&&) = delete;

  const std::filesystem::path& path() const { return path_; }        // the final name
  const std::filesystem::path& partial() const { return partial_; }  // where to write
  // Renames the partial file, if one was written, to the final name; throws
  // std::runtime_error when it cannot.
  void commit();

 private:
  std::filesystem::path path_, partial_;
  bool done_ = false;
};

}  // namespace trailswarm
