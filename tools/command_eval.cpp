// `trailswarm eval`: the trail bench (issue 3). Datasets and protocols in tools/eval/dataset.hpp,
// methods in tools/eval/evaluate.hpp, reports in tools/eval/report.hpp.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <tbb/parallel_for.h>
#include <trailswarm/threads.hpp>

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

struct EvalArguments {
  std::string dataset, protocol, select = "all", methods = built_methods(), size, sweep, json,
                                 markdown, frames_csv, plot, tradeoff, gallery, export_to, ego_mask;
  int runs = 5, frames = 60, threads = 0;
  bool force = false, quiet = false;
  ConfigOptions config;
};

// The redtail: check: the trail's side on stills without masks.
void report_sides(const EvalArguments& o, const ReportInfo& info, const Results& results) {
  const std::vector<SideSummary> sides = summarise_sides(results);
  std::cout << side_table(sides);
  if (!o.json.empty()) write_side_json(o.json, info, results, sides);
  if (!o.markdown.empty()) write_side_markdown(o.markdown, info, results, sides);
  if (!o.frames_csv.empty()) write_frames_csv(o.frames_csv, results);
}

int eval(const EvalArguments& o, const CLI::App& app, const std::string& command) {
  const std::string& dataset = o.dataset;
  const std::string kind = dataset.substr(0, dataset.find(':'));
  const bool sides = kind == "redtail";  // stills with a side, no masks
  const Config config = o.config.load();
  const std::string protocol_list = !o.protocol.empty() ? o.protocol
                                    : kind == "seq"     ? "runs"
                                    : sides             ? "static"
                                                        : "sway";
  const std::vector<Protocol> protocols =
      usage_checked([&] { return parse_protocols(protocol_list); });
  const int frames = app.count("--frames") ? o.frames : sides ? 30 : 60;
  if (std::count(protocols.begin(), protocols.end(), Protocol::kSway) && frames < 10)
    throw UsageError("--frames expects an integer in [10, 100000] for the sway protocol, got '" +
                     std::to_string(frames) + "'");
  for (const auto& [option, given] : {std::pair{"--plot", !o.plot.empty()},
                                      {"--tradeoff", !o.tradeoff.empty()},
                                      {"--gallery", !o.gallery.empty()},
                                      {"--export", app.count("--export") > 0}})
    if (sides && given)
      throw UsageError(std::string(option) + " needs trail masks; redtail: stills have none");
  if (protocols.size() > 1 && app.count("--export"))
    throw UsageError("--export writes one protocol's sequences, got '" + protocol_list + "'");
  ProtocolOptions protocol;
  protocol.sway.frames = frames;
  if (!o.size.empty()) protocol.sway.size = parse_size(o.size);
  protocol.sway.seed = static_cast<std::uint64_t>(config.seed);
  protocol.ego_mask = o.ego_mask;
  const std::string& selector = o.select;
  const std::vector<Method> methods = usage_checked([&] {
    return parse_methods(o.methods, [](const std::string& notice) {
      std::fprintf(stderr, "eval: %s\n", notice.c_str());
    });
  });
  const int runs = o.runs;
  const ThreadLimit threads(o.threads);

  const std::vector<SequenceSpec> specs =
      usage_checked([&] { return open_protocols(dataset, protocol, protocols, selector); });
  if (app.count("--export")) {
    export_sequences(o.export_to, specs, o.force);
    return 0;
  }
  const std::vector<Variant> variants = make_variants(
      methods, config, o.sweep.empty() ? std::nullopt : std::optional<std::string>(o.sweep));

  std::string protocol_names;
  for (const Protocol p : protocols)
    protocol_names += (protocol_names.empty() ? "" : ",") + std::string(protocol_name(p));
  const ReportInfo info{command, dataset, protocol_names, selector, config.seed};
  std::fprintf(stderr, "eval: %zu sequences x %zu methods x %d runs (%s protocol)\n", specs.size(),
               variants.size(), runs, info.protocol.c_str());
  const Results results = evaluate(specs, variants, runs, !o.quiet);
  std::fprintf(stderr, "eval: %.1f s wall time\n", results.seconds);
  if (sides) {
    report_sides(o, info, results);
    return 0;
  }
  const std::vector<VariantSummary> summaries = summarise(results);
  std::cout << summary_table(summaries) << "\n"
            << presence_table(summaries) << "\n"
            << evidence_table(summaries);
  if (!o.json.empty()) write_json(o.json, info, results, summaries);
  if (!o.markdown.empty()) write_markdown(o.markdown, info, results, summaries);
  if (!o.frames_csv.empty()) write_frames_csv(o.frames_csv, results);
  if (!o.plot.empty()) write_plot(o.plot, results, summaries);
  if (!o.tradeoff.empty()) write_tradeoff_plot(o.tradeoff, summaries);
  if (!o.gallery.empty()) {
    const auto files = write_gallery(o.gallery, specs, variants.front(), summaries.front());
    std::fprintf(stderr, "eval: %zu gallery images in %s\n", files.size(), o.gallery.c_str());
  }
  return 0;
}

}  // namespace

Action declare_eval(CLI::App& app) {
  auto o = std::make_shared<EvalArguments>();
  app.add_option("--dataset", o->dataset,
                 "ycor:DIR (the YCOR stills with their labels), seq:DIR (a folder of labelled "
                 "sequences, as --export writes them) or redtail:DIR (stills and "
                 "DERIVED_labels.csv: the side check, the trail's side left/centre/right against "
                 "the labels' trail_position_seen_by_eye)")
      ->type_name("D")
      ->required();
  app.add_option("--protocol", o->protocol,
                 "how the data become sequences: sway (each still seen by a swaying virtual "
                 "camera), static (each still repeated), runs (consecutive stills, or seq: "
                 "sequences as they are), no-trail, cut; a comma list scores several in one "
                 "report, names prefixed protocol/ (e.g. sway,no-trail: presence against views "
                 "without a trail) (default: runs for seq:, sway for ycor:, static for redtail:, "
                 "which also takes sway)")
      ->type_name("P[,P...]");
  app.add_option("--select", o->select,
                 "which sequences, terms applied in turn: all, tune, report, every:K[:R], "
                 "stride:K, first:N, name:NAME")
      ->type_name("S")
      ->capture_default_str();
  app.add_option("--methods", o->methods,
                 "comma-separated methods to score (opencv-sr and opencv-fg only in a build "
                 "with OpenCV contrib)")
      ->type_name("M,...")
      ->capture_default_str();
  add_integer(app, "--runs", o->runs, 1, 100, "runs per method, detector seeds seed..seed+N-1")
      ->capture_default_str();
  add_integer(app, "--frames", o->frames, 1, 100000,
              "frames per sequence of the sway, static, no-trail and cut protocols (sway: 10 or "
              "more; default 60, 30 for redtail:)");
  app.add_option("--size", o->size, "the sway camera's view, pixels")->type_name("WxH");
  add_config_options(app, o->config);
  add_threads_option(app, o->threads);
  app.add_option("--sweep", o->sweep,
                 "score each method that uses the configuration once per value of a config key")
      ->type_name("KEY=V1,V2,...");
  app.add_option("--json", o->json, "the full report as JSON")->type_name("F");
  app.add_option("--markdown", o->markdown, "the report's tables as Markdown")->type_name("F");
  app.add_option("--frames-csv", o->frames_csv, "one row per frame, method and run")
      ->type_name("F");
  app.add_option("--plot", o->plot, "success per sequence and method")->type_name("F.png");
  app.add_option("--tradeoff", o->tradeoff,
                 "success against blob coverage, one point per method (with --sweep "
                 "output.threshold=...)")
      ->type_name("F.png");
  app.add_option("--gallery", o->gallery,
                 "failing frames of the worst sequences for the first method, as images")
      ->type_name("DIR");
  app.add_option("--ego-mask", o->ego_mask,
                 "the ego vehicle, static and runs protocols only: auto builds a mask per camera "
                 "mount from the YCOR void labels; FILE applies one mask to every sequence; every "
                 "method is given it and scoring ignores its pixels")
      ->type_name("auto|FILE");
  app.add_flag("--quiet", o->quiet, "no progress lines");
  app.add_option("--export", o->export_to,
                 "write the protocol's sequences as a seq: dataset instead of scoring them")
      ->type_name("seq:DIR");
  app.add_flag("--force", o->force, "with --export: overwrite existing sequences");
  return [o, &app](const std::string& command_line) { return eval(*o, app, command_line); };
}

}  // namespace trailswarm::cli
