#include "tools/run_outputs.hpp"

namespace trailswarm {
namespace fs = std::filesystem;

fs::path RunOutputs::add(const fs::path& path) {
  std::error_code error;
  const fs::path folder = path.parent_path().empty() ? "." : path.parent_path();
  fs::create_directories(folder, error);
  if (error || !fs::is_directory(folder))
    throw OutputError("output folder '" + folder.string() + "' cannot be created");
  if (!force_ && fs::exists(path))
    throw OutputError("'" + path.string() + "' already exists; pass --force to overwrite it");
  files_.emplace_back(folder / path.filename());
  return files_.back().partial();
}

void RunOutputs::commit() {
  for (StagedFile& file : files_) file.commit();
}

std::ofstream open_text(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw OutputError("cannot write '" + path.string() + "'");
  return out;
}

void close_text(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out) throw OutputError("writing '" + path.string() + "' failed");
}

}  // namespace trailswarm
