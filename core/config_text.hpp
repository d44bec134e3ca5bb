// A small, strict reader for configuration text: the subset of YAML that `trailswarm config
// --dump` writes (nested block mappings, block and flow lists of scalars, comments, plain and
// quoted scalars) and all of JSON. Our own parser rather than cv::FileStorage, because OpenCV
// 4.6's YAML reader never returns on some malformed text (found twice by fuzz_config) and cannot
// be fixed from here; this one is linear in the input and names the line of every error.
#pragma once

#include <string>
#include <vector>

namespace trailswarm {

struct TextEntry;

// A parsed value. Scalars keep their text; whether it was quoted decides if it may be a number.
struct TextNode {
  enum class Kind { kScalar, kList, kMap };
  Kind kind = Kind::kScalar;
  std::string text;  // scalar text, without quotes; "null" for YAML/JSON null or an empty value
  bool quoted = false;
  std::vector<TextNode> items;     // kList
  std::vector<TextEntry> entries;  // kMap, in file order
  int line = 0;                    // 1-based line of the value
};

struct TextEntry {
  std::string key;
  TextNode value;
};

// Parse errors throw ConfigError ("config: malformed yaml, line 3: ...").
TextNode parse_yaml_text(const std::string& text);
TextNode parse_json_text(const std::string& text);

}  // namespace trailswarm
