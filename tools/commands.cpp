// The trailswarm commands: what each does, notes and examples for its --help, and where its
// options are declared (tools/command_*.cpp).
#include "tools/cli.hpp"

namespace trailswarm::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> kCommands = {
      {"run", "Detects the trail in every frame; writes <dir>/frames.csv and <dir>/overlay.mp4.",
       kSessionNotes,
       R"(  trailswarm run --input walk.mp4 --out out/walk
  trailswarm run --input frames/ --out out/f --no-video --jsonl out/f/frames.jsonl
  trailswarm run --input camera:0 --out out/live --max-frames 600 --mosaic
  trailswarm run --input walk.mp4 --out out/walk2 --config my.yaml --seed 3 --threads 2
  trailswarm run --input walk.mp4 --out out/hood --ego-mask hood.png
)",
       declare_run},
      {"demo",
       "Generates the embedded procedural trail sequence, runs on it as `run` does and prints the "
       "success rate against its ground truth (after a 20-frame warm-up).",
       kSessionNotes,
       R"(  trailswarm demo --out out/demo
  trailswarm demo --out out/demo --mosaic --jsonl out/demo/frames.jsonl --force
  trailswarm demo --out out/still --frames 50 --mosaic --no-video --snapshot docs/overlay.png \
                  --snapshot-width 720
)",
       declare_demo},
      {"config",
       "Prints the configuration (defaults, or F merged over them) as commented YAML, or the "
       "parameter reference as Markdown (docs/config.md).",
       "", R"(  trailswarm config --dump > my.yaml
  trailswarm config --dump --config my.yaml --seed 3
  trailswarm config --markdown > docs/config.md
)",
       declare_config},
      {"eval",
       "Scores every method on the dataset's sequences (docs/model.md, section 9) and prints the "
       "summary and presence tables, or for redtail: the trail's side on each still; --export "
       "writes the protocol's sequences instead (docs/results.md).",
       "Methods: adaptive and base (the detector's two models), classic (the field on S = (C^I + "
       "C^C)/2, no swarm), opencv-sr and opencv-fg (OpenCV's static saliency into the same field), "
       "constant (a fixed ellipse where the trail usually is; prior, its old name, is a "
       "deprecated alias), colour-seg (per-frame colour "
       "segmentation). A method that uses the configuration runs with detector seeds seed to "
       "seed + runs - 1. Presence (trail reported, false alarms, the empty frames the confidence "
       "keeps at 90% and 95% of the trail frames) counts the frames after the first 10 of their "
       "view, from a cold start. The side check reads the trail's side from its near part, the "
       "centreline's mean x over the lower third of the rows (centre: the middle quarter of the "
       "width), and the labels' side from the first of left, right or centre in "
       "trail_position_seen_by_eye (\"slightly left/right\": centre).",
       R"(  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --select report,stride:8 --json out/sway.json
  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --protocol runs --methods adaptive,base --runs 3
  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --select tune --sweep field.input_gain=2,2.5,3
  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --protocol static --ego-mask auto --runs 1
  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --select first:10 --export seq:out/sway-seq
  trailswarm eval --dataset ycor:$TRAILSWARM_DATA_DIR/ycor --select tune --protocol sway,no-trail --runs 1
  trailswarm eval --dataset redtail:$TRAILSWARM_DATA_DIR/redtail --methods adaptive,constant,colour-seg
  trailswarm eval --dataset redtail:$TRAILSWARM_DATA_DIR/redtail --protocol static,sway --frames 60
)",
       declare_eval},
      {"bench",
       "Decodes the input into memory (not timed), processes N frames cycling through it and "
       "prints fps, latency percentiles, per-stage medians and the frame floor as JSON.",
       "", R"(  trailswarm bench --frames 2000 --mode sync --threads 1 --json out/sync1.json
  trailswarm bench --input $TRAILSWARM_DATA_DIR/orfd_sequence --frames 2000 --threads 2
  trailswarm bench --frames 300 --trace out/trace.json
)",
       declare_bench},

  };
  return kCommands;
}

}  // namespace trailswarm::cli
