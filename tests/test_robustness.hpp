// What the robustness tests share: running the built CLI, scratch folders, reading outputs.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/scratch_path.hpp"
#include "tests/test_cli_runner.hpp"

namespace trailswarm::robustness {

namespace fs = std::filesystem;

using testing_cli::cli;
using testing_cli::CliResult;
using testing_cli::lines;
using testing_cli::write_text;

// A scratch folder per test, removed afterwards.
class ScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = testing_scratch::scratch_path("trailswarm_robust_" +
                                         std::string(info->test_suite_name()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// The regular files in a folder (none if it does not exist), by name.
inline std::vector<std::string> files_in(const fs::path& folder) {
  std::vector<std::string> names;
  std::error_code error;
  if (!fs::is_directory(folder, error)) return names;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in:\n" << (text)

}  // namespace trailswarm::robustness
