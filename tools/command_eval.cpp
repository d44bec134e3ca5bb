// `trailswarm eval`: the trail bench (issue 3). Datasets and protocols in tools/eval/dataset.hpp,
// methods in tools/eval/evaluate.hpp, reports in tools/eval/report.hpp.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include <tbb/parallel_for.h>

#include "core/threads.hpp"
#include "tools/cli.hpp"
#include "tools/eval/dataset.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/eval/gallery.hpp"
#include "tools/eval/report.hpp"

namespace trailswarm::cli {
namespace {

namespace fs = std::filesystem;
using namespace trailswarm::eval;

// Turns a bad argument found by the eval library into a usage error (exit code 2).
template <typename F>
auto usage_checked(F f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

cv::Size parse_size(const std::string& text) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 ||
      h > 8192)
    throw UsageError("--size expects WxH with both in [16, 8192], got '" + text + "'");
  return {w, h};
}

// --sweep key=v1,v2,...: the base configuration with key set to each value in turn.
std::vector<std::pair<std::string, Config>> sweep_configs(const std::string& sweep,
                                                          const Config& base) {
  const auto eq = sweep.find('=');
  const std::string key = sweep.substr(0, eq);
  if (eq == std::string::npos || eq + 1 == sweep.size())
    throw UsageError("--sweep expects key=v1,v2,..., got '" + sweep + "'");
  const auto& table = parameter_table();
  if (std::none_of(table.begin(), table.end(), [&](const ParamInfo& p) { return p.key == key; }))
    throw UsageError("--sweep: unknown config key '" + key + "' (see trailswarm config --dump)");
  std::vector<std::pair<std::string, Config>> configs;
  std::stringstream values(sweep.substr(eq + 1));
  for (std::string value; std::getline(values, value, ',');) {
    // Keys given later override the dump's nested ones (keys apply in file order).
    const Config config = Config::parse(base.dump() + "\n" + key + ": " + value + "\n");
    configs.emplace_back(key + "=" + value, config);
  }
  return configs;
}

std::vector<Variant> make_variants(const std::vector<Method>& methods, const Config& base,
                                   const std::optional<std::string>& sweep) {
  std::vector<Variant> variants;
  if (!sweep) {
    for (Method m : methods) variants.push_back({method_name(m), m, base});
    return variants;
  }
  const auto configs = sweep_configs(*sweep, base);
  for (Method m : methods) {
    if (!uses_config(m)) {
      variants.push_back({method_name(m), m, base});
      continue;
    }
    for (const auto& [label, config] : configs)
      variants.push_back({std::string(method_name(m)) + " " + label, m, config});
  }
  return variants;
}

void export_sequences(const std::string& target, const std::vector<SequenceSpec>& specs,
                      bool force) {
  if (target.rfind("seq:", 0) != 0 || target.size() == 4)
    throw UsageError("--export expects seq:<dir>, got '" + target + "'");
  const fs::path dir = target.substr(4);
  for (const SequenceSpec& spec : specs)
    if (fs::exists(dir / spec.name) && !force)
      throw std::runtime_error("'" + (dir / spec.name).string() +
                               "' exists; use --force to overwrite");
  tbb::parallel_for(0, static_cast<int>(specs.size()), [&](int s) {
    fs::remove_all(dir / specs[s].name);
    export_sequence(specs[s].load(), dir / specs[s].name);
  });
  std::fprintf(stderr, "eval: exported %zu sequences to %s\n", specs.size(), dir.c_str());
}

}  // namespace

int command_eval(int argc, char** argv) {
  const Arguments args =
      parse(argc, argv,
            {"--dataset", "--protocol", "--methods", "--runs", "--select", "--frames", "--size",
             "--config", "--seed", "--threads", "--json", "--markdown", "--frames-csv", "--plot",
             "--tradeoff", "--gallery", "--export", "--sweep", "--ego-mask"},
            {"--force", "--quiet"});
  const std::string dataset = args.require("--dataset");
  const Config config = load_config(args);
  ProtocolOptions protocol;
  protocol.protocol = usage_checked([&] {
    return parse_protocol(
        args.get("--protocol").value_or(dataset.rfind("seq:", 0) == 0 ? "runs" : "sway"));
  });
  protocol.sway.frames =
      args.integer("--frames", 60, protocol.protocol == Protocol::kSway ? 10 : 1, 100000);
  if (auto size = args.get("--size")) protocol.sway.size = parse_size(*size);
  protocol.sway.seed = static_cast<std::uint64_t>(config.seed);
  protocol.ego_mask = args.get("--ego-mask").value_or("");
  const std::string selector = args.get("--select").value_or("all");
  const std::vector<Method> methods =
      usage_checked([&] { return parse_methods(args.get("--methods").value_or(built_methods())); });
  const int runs = args.integer("--runs", 5, 1, 100);
  const ThreadLimit threads(args.integer("--threads", 0, 1, 256));

  const std::vector<SequenceSpec> specs =
      usage_checked([&] { return select(open_dataset(dataset, protocol), selector); });
  if (auto target = args.get("--export")) {
    export_sequences(*target, specs, args.has("--force"));
    return 0;
  }
  const std::vector<Variant> variants = make_variants(methods, config, args.get("--sweep"));

  std::string command = "trailswarm";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  const ReportInfo info{command, dataset, protocol_name(protocol.protocol), selector, config.seed};
  std::fprintf(stderr, "eval: %zu sequences x %zu methods x %d runs (%s protocol)\n", specs.size(),
               variants.size(), runs, info.protocol.c_str());
  const Results results = evaluate(specs, variants, runs, !args.has("--quiet"));
  const std::vector<VariantSummary> summaries = summarise(results);
  std::cout << summary_table(summaries) << "\n" << evidence_table(summaries);
  std::fprintf(stderr, "eval: %.1f s wall time\n", results.seconds);
  if (auto file = args.get("--json")) write_json(*file, info, results, summaries);
  if (auto file = args.get("--markdown")) write_markdown(*file, info, results, summaries);
  if (auto file = args.get("--frames-csv")) write_frames_csv(*file, results);
  if (auto file = args.get("--plot")) write_plot(*file, results, summaries);
  if (auto file = args.get("--tradeoff")) write_tradeoff_plot(*file, summaries);
  if (auto dir = args.get("--gallery")) {
    const auto files = write_gallery(*dir, specs, variants.front(), summaries.front());
    std::fprintf(stderr, "eval: %zu gallery images in %s\n", files.size(), dir->c_str());
  }
  return 0;
}

}  // namespace trailswarm::cli
