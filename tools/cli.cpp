#include "tools/cli.hpp"

#include <algorithm>
#include <charconv>
#include <iostream>
#include <memory>
#include <sstream>

namespace trailswarm::cli {
namespace {

constexpr std::size_t kWidth = 100;  // help lines are wrapped at this column

// Items filled into lines of at most kWidth, the first starting at column `first` (already
// written by the caller), the others indented by `indent`; an item is never broken.
std::string fill(const std::vector<std::string>& items, std::size_t first, std::size_t indent) {
  std::string out;
  std::size_t column = first;
  for (const std::string& item : items) {
    if (!out.empty() && column + 1 + item.size() > kWidth) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (!out.empty()) {
      out += ' ';
      ++column;
    }
    out += item;
    column += item.size();
  }
  return out;
}

// Text filled word by word.
std::string wrap(const std::string& text, std::size_t first, std::size_t indent) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return fill(words, first, indent);
}

bool is_help(const CLI::App& app, const CLI::Option* option) {
  return option == app.get_help_ptr();
}

// "--input X", "-h, --help".
std::string option_label(const CLI::Option* option) {
  std::string label;
  for (const std::string& s : option->get_snames()) label += "-" + s + ", ";
  for (const std::string& l : option->get_lnames()) label += "--" + l + ", ";
  label.resize(label.size() - 2);
  if (!option->get_type_name().empty()) label += " " + option->get_type_name();
  return label;
}

// The options in usage form: "--input X", "--out DIR", "[--config F]", "[--force]".
std::vector<std::string> usage_options(const CLI::App& app) {
  std::vector<std::string> items;
  for (const CLI::Option* option : app.get_options()) {
    if (is_help(app, option)) continue;
    const std::string label = option_label(option);
    items.push_back(option->get_required() ? label : "[" + label + "]");
  }
  return items;
}

std::string usage_line(const CLI::App& app) {
  const std::string start = "usage: " + app.get_name() + " ";
  return start + fill(usage_options(app), start.size(), start.size()) + "\n";
}

// The help of one command, from what its options declare.
class HelpFormatter final : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const override {
    std::size_t column = 0;
    for (const CLI::Option* option : app->get_options())
      column = std::max(column, option_label(option).size());
    column = std::min<std::size_t>(column + 4, 24);
    std::string out =
        usage_line(*app) + "\n" + wrap(app->get_description(), 0, 0) + "\n\noptions:\n";
    for (const CLI::Option* option : app->get_options()) {
      const std::string label = "  " + option_label(option);
      out += label.size() + 1 > column ? label + "\n" + std::string(column, ' ')
                                       : label + std::string(column - label.size(), ' ');
      std::string description = option->get_description();
      if (!option->get_default_str().empty())
        description += " (default " + option->get_default_str() + ")";
      out += wrap(description, column, column) + "\n";
    }
    return out + app->get_footer();
  }
};

std::unique_ptr<CLI::App> make_app(const Command& command, Action& action) {
  auto app = std::make_unique<CLI::App>(command.summary, std::string("trailswarm ") + command.name);
  app->formatter(std::make_shared<HelpFormatter>());
  app->set_help_flag("-h,--help", "this help");
  app->option_defaults()->disable_flag_override();  // --force=no is an error, not a value
  std::string footer = command.notes;
  if (!footer.empty()) footer = "\n" + wrap(footer, 0, 0) + "\n";
  app->footer(footer + "\nexamples:\n" + command.examples);
  action = command.declare(*app);
  return app;
}

// The parser's message, or where it speaks of argument counts, what is wrong in this tool's
// words: an unknown option, a missing value, an option given twice, a value given to a switch.
std::string parse_message(const CLI::App& app, const std::string& command,
                          const CLI::ParseError& error) {
  const std::vector<std::string> extra = app.remaining();
  if (dynamic_cast<const CLI::ExtrasError*>(&error) && !extra.empty())
    return (extra.front().rfind('-', 0) == 0 ? "unknown option '" : "unexpected argument '") +
           extra.front() + "' for '" + command + "'";
  const std::string what = error.what();
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error)) {
    // CLI11 starts the message with the option's name: "--seed: 1 required N missing", and for
    // a switch without its dashes: "force was given a disallowed flag override"
    std::string name = what.substr(0, what.find_first_of(": "));
    if (name.rfind('-', 0) != 0) name = "--" + name;
    if (const CLI::Option* option = app.get_option_no_throw(name)) {
      if (option->get_expected_max() == 0) return name + " is a switch: it takes no value";
      if (option->count() > 1) return name + " given " + std::to_string(option->count()) + " times";
      return name + " needs a value (" + option->get_type_name() + ")";
    }
  }
  return what;
}

}  // namespace

std::string overview(const std::vector<Command>& commands) {
  std::string out =
      "usage: trailswarm <command> [options]   (trailswarm <command> --help for details)\n\n"
      "commands:\n";
  constexpr std::size_t kIndent = 10;  // "  command "
  for (const Command& command : commands) {
    Action action;
    const auto app = make_app(command, action);
    std::string name = std::string("  ") + command.name;
    name.resize(kIndent, ' ');
    out += name + fill(usage_options(*app), kIndent, kIndent) + "\n" + std::string(kIndent, ' ') +
           wrap(command.summary, kIndent, kIndent) + "\n";
  }
  return out + "  version   " +
         wrap(
             "Prints the version (also trailswarm --version): the release, and the git commit "
             "when built from a checkout.",
             kIndent, kIndent) +
         "\n";
}

std::string help(const Command& command) {
  Action action;
  return make_app(command, action)->help();
}

int run(const Command& command, int argc, char** argv) {
  Action action;
  const auto app = make_app(command, action);
  try {
    try {
      app->parse(argc - 1, argv + 1);  // argv[1], the command, stands for the program name
    } catch (const CLI::CallForHelp&) {
      std::cout << app->help();
      return 0;
    } catch (const CLI::ParseError& e) {
      throw UsageError(parse_message(*app, command.name, e));
    }
    std::string command_line = "trailswarm";
    for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
    return action(command_line);
  } catch (const UsageError& e) {
    std::cerr << "trailswarm " << command.name << ": " << e.what() << "\n\n"
              << usage_line(*app) << "(trailswarm " << command.name
              << " --help lists the options)\n";
    return 2;
  }
}

CLI::Option* add_integer(CLI::App& app, const std::string& name, int& value, int lo, int hi,
                         const std::string& description) {
  const auto check = [name, lo, hi](std::string& text) -> std::string {
    int parsed = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
    if (ec == std::errc() && end == text.data() + text.size() && parsed >= lo && parsed <= hi)
      return {};
    return "expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" +
           text + "'";
  };
  return app.add_option(name, value, description)->type_name("N")->check(CLI::Validator(check, ""));
}

Config ConfigOptions::load() const {
  Config config = file.empty() ? Config{} : Config::load(file);
  if (seed_option->count()) config.seed = seed;
  config.validate();
  return config;
}

void add_config_options(CLI::App& app, ConfigOptions& options) {
  app.add_option("--config", options.file,
                 "YAML or JSON configuration merged over the defaults (trailswarm config --dump "
                 "writes them all)")
      ->type_name("F");
  options.seed_option = add_integer(app, "--seed", options.seed, 0, 2147483647,
                                    "seed of the random streams (overrides the configuration's)");
}

void add_threads_option(CLI::App& app, int& threads) {
  add_integer(app, "--threads", threads, 1, 256, "worker threads (default: all cores)");
}

void add_trace_option(CLI::App& app, std::string& file) {
  app.add_option("--trace", file,
                 "Chrome trace events, one span per stage per frame on the thread that ran it "
                 "(open in Perfetto; docs/profiling.md)")
      ->type_name("F.json");
}

const char* const kSessionNotes =
    "Outputs are written under temporary names (*.partial.*) and renamed when complete. Progress "
    "goes to stderr: a bar with frames/s and ETA on a terminal, a plain line every 25 frames "
    "otherwise. Ctrl-C stops after the frames in flight (at most 4) with every output complete "
    "and valid (exit code 130).";

void add_session_options(CLI::App& app, SessionOptions& options) {
  app.add_option("--out", options.out, "output folder (created): frames.csv and overlay.mp4")
      ->type_name("DIR")
      ->required();
  add_config_options(app, options.config);
  options.ego_mask_option =
      app.add_option("--ego-mask", options.ego_mask,
                     "the ego vehicle in view (hood, bumper): an 8-bit image, non-zero on the "
                     "vehicle, scaled to the frame; no stage looks at those pixels (sets "
                     "frame.ego_mask over the configuration's; \"\" for none)")
          ->type_name("F");
  add_threads_option(app, options.threads);
  app.add_option("--jsonl", options.jsonl,
                 "also write one JSON object per frame to F (the CSV's values, the homography "
                 "and the stage times)")
      ->type_name("F");
  app.add_flag("--mosaic", options.mosaic,
               "the overlay shows beside the frame the paper's Fig. 1 maps: C^I, C^C, P^I, P^C, "
               "F and the saliency S");
  app.add_option("--snapshot", options.snapshot,
                 "write the last frame's overlay (with --mosaic, the mosaic) as an image")
      ->type_name("F.png");
  add_integer(app, "--snapshot-width", options.snapshot_width, 16, 8192,
              "scale the snapshot to N pixels wide with 32 levels per channel: a small PNG for "
              "documentation");
  app.add_flag("--no-video", options.no_video, "no overlay.mp4");
  app.add_flag("--force", options.force, "overwrite existing results (otherwise the run refuses)");
}

RunOptions SessionOptions::run_options() const {
  if (snapshot_width && snapshot.empty()) throw UsageError("--snapshot-width needs --snapshot");
  RunOptions options;
  options.out_dir = out;
  options.max_frames = max_frames;
  options.write_video = !no_video;
  options.mosaic = mosaic;
  options.jsonl = jsonl;
  options.snapshot = snapshot;
  options.snapshot_width = snapshot_width;
  options.force = force;
  return options;
}

Config SessionOptions::load_config() const {
  Config loaded = config.load();
  if (ego_mask_option->count()) loaded.frame.ego_mask = ego_mask;
  return loaded;
}

}  // namespace trailswarm::cli
