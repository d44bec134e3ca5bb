#include "core/staged_file.hpp"

#include <stdexcept>
#include <utility>

namespace trailswarm {
namespace fs = std::filesystem;

StagedFile::StagedFile(fs::path path)
    : path_(std::move(path)),
      partial_(path_.parent_path() /
               (path_.stem().string() + ".partial" + path_.extension().string())) {}

StagedFile::~StagedFile() {
  if (done_) return;
  std::error_code ignored;
  fs::remove(partial_, ignored);
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : path_(std::move(other.path_)),
      partial_(std::move(other.partial_)),
      done_(std::exchange(other.done_, true)) {}

void StagedFile::commit() {
  std::error_code error;
  if (fs::exists(partial_, error)) fs::rename(partial_, path_, error);
  if (error)
    throw std::runtime_error("cannot rename '" + partial_.string() + "' to '" + path_.string() +
                             "': " + error.message());
  done_ = true;
}

}  // namespace trailswarm
