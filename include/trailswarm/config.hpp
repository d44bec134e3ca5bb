// The engine's configuration: every parameter of docs/../spec with its name, default, range and a
// one-line description. The table in config.cpp is the single source of truth: loading, dumping,
// validation and the documentation all walk it.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace trailswarm {

// Thrown for any invalid configuration; the message names the key and the allowed range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Model { kAdaptive, kBase };
// What feeds the field: the swarm's S = (P^I + P^C)/2, or the classical S = (C^I + C^C)/2.
enum class SaliencySource { kSwarm, kConspicuity };
enum class Normalisation { kItti, kMinMax };
enum class Opponency { kItti, kContrast };
enum class ReferenceUpdate { kText, kPrinted };
// The back-projection B: the reference histogram scaled to its largest bin (paper), or the ratio
// p(T|c) = h_T / (h_T + h_B) of a trail and a background histogram.
enum class Backprojection { kReference, kRatio };
enum class BlobThreshold { kAbsolute, kRelative };
// The trail region: the blob grown through F above output.region_threshold, or through the
// back-projection B above it (the learned trail colours; the field's variant for the base model).
enum class RegionSource { kField, kAppearance };
// Which masks a FrameResult holds: the blob's and the region's at map and input size, at map
// size only, or none. Scaling them to the input costs more than the rest of the output stage;
// every other output is the same whichever is chosen.
enum class OutputMasks { kInput, kMap, kNone };
// Where a p-ant lays its pheromone: on the pixels it visited (paper), or on each visited row's
// trail hypothesis, the span between the centre behaviour's boundaries.
enum class DepositSpan { kPath, kHypothesis };
// The centre behaviour's trail boundary on a row: where C drops below centre_threshold times the
// path mean c-bar, where |C - c-bar| exceeds centre_threshold c-bar (either polarity), or where the
// back-projection B drops below centre_threshold times its path mean (adaptive model).
enum class CentreBoundary { kDrop, kContrast, kAppearance };
// The field's input: S as it is, or S divided by its maximum (a gain that adapts to how much
// pheromone the swarm laid this frame).
enum class FieldInput { kRaw, kMaxNormalised };
// What scales the normalised input: nothing, or the frame's trail evidence, how much more
// trail-coloured (B) the pixels the p-ants marked are than the frame as a whole (adaptive model).
enum class FieldEvidence { kNone, kAppearance };

struct FrameConfig {
  int processing_width = 640;
  int processing_height = 480;
  int map_width = 160;
  int map_height = 120;
  int max_input_pixels = 50'000'000;  // larger input frames are rejected (InputError)
  // The ego vehicle in view (hood, bumper): excluded from every stage. ego_mask: an 8-bit image,
  // non-zero on the vehicle, scaled to the frame (any vehicle pixel under a pixel masks it; empty:
  // none); ego_bottom: the bottom fraction of the rows. Both may be given; their union is masked.
  std::string ego_mask;
  float ego_bottom = 0.0f;
};

struct ConspicuityConfig {
  std::vector<int> centre_levels = {2, 3};
  std::vector<int> surround_deltas = {2, 3};
  Normalisation normalisation = Normalisation::kItti;
  Opponency opponency = Opponency::kItti;
  float local_max_threshold = 0.1f;
};

struct SwarmConfig {
  int rounds = 100;     // n
  int iterations = 20;  // eta; the spec proposes 120, see docs/architecture.md
  int batch_size = 1;
  float lambda = 0.1f;
  float rho0 = 0.1f;
  float rho_final = 0.9f;
  float window_width = 0.1f;    // delta_w / w
  float window_height = 0.05f;  // delta_h / h
  float creation_rows = 0.1f;   // z in [0, creation_rows * h]
  int max_rejections = 1000;
  int field_step = 1;  // receptive-field pixels per step
  float alpha_greedy = 1.0f;
  float alpha_track = 0.5f;
  float alpha_centre = 2.0f;  // the spec proposes 1, see docs/architecture.md
  float alpha_ahead = 0.5f;
  float alpha_commit = 0.5f;
  float alpha_appearance = 0.0f;
  float gamma0 = 0.5f;
  float gamma_decay = 0.98f;
  float centre_threshold = 0.5f;
  int centre_max_scan = 20;
  float epsilon0 = 0.008f;
  float beta = 0.01f;
  float upsilon = 0.2f;
  DepositSpan deposit = DepositSpan::kPath;
  CentreBoundary centre_boundary = CentreBoundary::kDrop;
};

struct BootstrapConfig {
  float band_initial = 0.10f;
  float band_growth = 0.005f;
};

struct MotionConfig {
  bool enabled = true;
  float scale = 0.25f;
  int max_corners = 100;
  float corner_quality = 0.01f;
  float corner_min_distance = 8.0f;
  int min_inliers = 20;
  float ransac_threshold = 3.0f;
};

struct FieldConfig {
  float sigma_excitation = 0.025f;
  float gain_excitation = 1.2f;
  float sigma_inhibition = 0.06f;
  float gain_inhibition = 1.5f;
  float coupling = 1.0f;
  float input_gain = 2.5f;
  FieldInput input = FieldInput::kMaxNormalised;
  FieldEvidence evidence = FieldEvidence::kNone;
  float evidence_floor = 0.1f, evidence_full = 0.3f;  // evidence mapped to the input weight 0..1
  float input_blur = 0.0f;  // sigma of a Gaussian blur of S before it drives the field, / w
  float resting_level = -0.3f;
  float dt_over_tau = 0.15f;
  int steps = 4;
};

struct AppearanceConfig {
  float kappa = 0.001f;
  ReferenceUpdate update = ReferenceUpdate::kText;
  float gate_width = 0.1f;
  // The rest of the gate: the confidence, the blob's share inside the previous frame's warped blob
  // (when there was one) and its distance to the ego vehicle, map pixels. 0: no condition.
  float gate_confidence = 0.0f, gate_overlap = 0.0f, gate_clearance = 0.0f;
  Backprojection backprojection = Backprojection::kReference;
  int margin = 2;  // ratio: h_T from the region eroded, h_B from outside it dilated, map pixels
};

struct OutputConfig {
  float threshold = 0.85f;
  BlobThreshold threshold_mode = BlobThreshold::kAbsolute;
  RegionSource region = RegionSource::kAppearance;
  float region_threshold = 0.05f;  // the trail region: F (or B) above this, connected to the blob
  OutputMasks masks = OutputMasks::kInput;
};

// Where the trail model takes its first appearance from before it has learned one: the layout
// prior (the bottom centre, where trails usually are, against what lies well away from it), or
// the pheromone (the pixels the p-ants marked against the others).
enum class TrailColdStart { kLayout, kPheromone };

// Stage T, the trail as one shape (docs/architecture.md, "The trail model").
struct TrailConfig {
  bool enabled = true;
  // The per-pixel evidence E = cue_weight * (sum of the cues' log ratios) + pheromone_weight *
  // S / max S + bias.
  float cue_weight = 1.0f;
  float pheromone_weight = 1.0f;
  float field_weight = 1.0f;  // E += field_weight * F~
  float bias = -0.2f;
  float learning_rate = 0.2f;  // of the trail and background histograms, per frame
  int learning_margin = 2;     // background: beyond this many map pixels from the region
  int tracked = 4;             // shapes kept from frame to frame (and refined)
  bool tracking = true;        // false: the previous shapes do not seed the search
  TrailColdStart cold_start = TrailColdStart::kLayout;
  // With the layout cold start, while the centre's fit judges no trail present, the sample is
  // also taken towards either side (centred at 0.25 w and 0.75 w); a side's fit is kept when its
  // presence log-odds exceed the centre's by side_margin. Off by default: it finds trails at the
  // frame's side (redtail) but costs a little on YCOR (docs/results.md).
  bool cold_start_sides = false;
  // With the layout cold start, while the first sample's fit judges no trail present, a sample
  // this narrow at the bottom (its half-width, a share of the width; the first's is 0.25) is
  // tried at the centre too, for a trail narrower than the first sample (the demo's); 0: never.
  float cold_start_narrow = 0.0f;
  float side_margin = 3.0f;
  int refine_passes = 3;  // pattern-search passes, each halving the steps
  int edge_radius = 6;    // row-by-row edge refinement: largest offset, map pixels
  float edge_step_cost = 0.5f, edge_offset_cost = 0.05f;
  // A two-track trail's grass median is cut out of the region when its pixels' mean evidence is
  // below -median_contrast (docs/model.md, "Medians"); median false: never.
  bool median = true;
  float median_contrast = 0.5f;
  // P-ants are created on this middle share of the trail's bottom span (0: the bootstrap band).
  float creation_share = 0.5f;
  // The field's input S is weighted by this outside the trail region (1: not at all).
  float field_outside = 0.5f;
  // Presence: log-odds z = bias + sum of weight * cue per frame (TrailEstimate::cues), filtered
  // as L <- memory * L + z; the trail is present when sigmoid(L) >= threshold. The weights up to
  // similarity are a logistic fit on the YCOR tuning split; the vegetation weights were chosen
  // on it, and are the default since they did better on the report split (docs/model.md,
  // "Presence"; examples/configs/empty-views.yaml holds a refit on empty views).
  float presence_bias = 3.85f, presence_contrast = -0.28f, presence_texture = 0.29f,
        presence_pheromone = -3.27f, presence_overlap = 0.0f, presence_bottom = -1.25f,
        presence_agreement = 10.0f, presence_interior = 1.82f, presence_learned = -9.0f,
        presence_similarity = -0.64f, presence_vegetation = -6.0f, presence_greener_flanks = 4.0f;
  float presence_memory = 0.5f;
  float presence_threshold = 0.5f;
  // The answer: the probability that the paper's blob lies on the trail when one is in view,
  // sigmoid(bias + sum of weight * cue) over the frame's cues; FrameResult::confidence is the
  // presence probability times it. A logistic fit of the blob's success on the YCOR tuning
  // split's sway frames, rounded (docs/model.md, "Confidence").
  float answer_bias = -9.58f, answer_contrast = 0.5f, answer_pheromone = 2.75f,
        answer_bottom = 6.38f, answer_similarity = 2.49f, answer_vegetation = -1.69f;
  // The first appearance is learned once a trail has been present this many frames in a row,
  // each at a presence probability of at least confirm_presence (0: any present frame counts);
  // a frame is reported from presence_threshold, but what is learned decides every later frame.
  // It is forgotten after forget_after frames in a row without a trail.
  int confirm_frames = 3, forget_after = 40;
  float confirm_presence = 0.0f;
  // A learned appearance that finds no trail on a frame is checked against the frame's own (the
  // cold start's first sample): where that judges a trail present at research_presence or above
  // (0: never checked), the scene has changed, and the learned appearance is forgotten.
  float research_presence = 0.0f;
};

struct Config {
  Model model = Model::kAdaptive;
  SaliencySource saliency = SaliencySource::kSwarm;
  int seed = 1;
  FrameConfig frame;
  ConspicuityConfig conspicuity;
  SwarmConfig swarm;
  BootstrapConfig bootstrap;
  MotionConfig motion;
  FieldConfig field;
  AppearanceConfig appearance;
  OutputConfig output;
  TrailConfig trail;

  bool adaptive() const { return model == Model::kAdaptive; }

  // Throws ConfigError if any value is out of range or the combination is inconsistent.
  void validate() const;

  // Reads YAML (the subset `dump()` writes: nested blocks, lists, comments, quoted or plain
  // scalars) or JSON, by extension; a key given twice takes its later value. Keys absent keep
  // their defaults; unknown keys, wrong types, NaN/inf and out-of-range values throw ConfigError.
  static Config load(const std::string& path);
  static Config parse(const std::string& text, const std::string& format = "yaml");
  // YAML with every parameter, its range and description as comments.
  std::string dump() const;
};

// One row of the parameter table: used by load/dump/validate and by docs generation.
struct ParamInfo {
  std::string key;                                // "swarm.rounds"
  std::string type;                               // "int", "float", "bool", "enum", "int list"
  std::string range;                              // human-readable allowed range
  std::string tag;                                // "paper" or "proposed" or "engine"
  std::string description;                        // one line
  std::function<std::string(const Config&)> get;  // value as YAML text
};
const std::vector<ParamInfo>& parameter_table();

}  // namespace trailswarm
