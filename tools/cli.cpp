#include "tools/cli.hpp"

#include <algorithm>
#include <charconv>

namespace trailswarm::cli {

int Arguments::integer(const std::string& name, int fallback, int lo, int hi) const {
  const auto text = get(name);
  if (!text) return fallback;
  int value = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc() || end != text->data() + text->size() || value < lo || value > hi)
    throw UsageError(name + " expects an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + *text + "'");
  return value;
}
Arguments parse(int argc, char** argv, const std::vector<std::string>& with_value,
                const std::vector<std::string>& switches) {
  Arguments args;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      if (args.values.count(a)) throw UsageError(a + " given twice");
      args.values[a] = argv[++i];
    } else if (std::find(switches.begin(), switches.end(), a) != switches.end()) {
      args.flags.push_back(a);
    } else {
      throw UsageError("unknown option '" + a + "' for '" + argv[1] + "'");
    }
  }
  return args;
}

Config load_config(const Arguments& args) {
  Config config = args.get("--config") ? Config::load(*args.get("--config")) : Config{};
  config.seed = args.integer("--seed", config.seed, 0, 2147483647);
  config.validate();
  return config;
}

RunOptions run_options(const Arguments& args) {
  RunOptions options;
  options.out_dir = args.require("--out");
  options.max_frames = args.integer("--max-frames", -1, 1, 100000000);
  options.write_video = !args.has("--no-video");
  options.mosaic = args.has("--mosaic");
  options.jsonl = args.get("--jsonl").value_or("");
  options.snapshot = args.get("--snapshot").value_or("");
  options.snapshot_width = args.integer("--snapshot-width", 0, 16, 8192);
  if (options.snapshot_width && options.snapshot.empty())
    throw UsageError("--snapshot-width needs --snapshot");
  options.force = args.has("--force");
  return options;
}

}  // namespace trailswarm::cli
