// Running the built trailswarm tool from a test, and small file helpers for its outputs.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace trailswarm::testing_cli {

struct CliResult {
  int exit_code;       // -1 if the tool did not exit normally (crash, signal)
  std::string output;  // stdout and stderr
};

// Runs the built trailswarm tool with the arguments (shell syntax) and waits for it.
inline CliResult cli(const std::string& args) {
  const std::string command = std::string(TRAILSWARM_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

inline std::vector<std::string> lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

}  // namespace trailswarm::testing_cli
