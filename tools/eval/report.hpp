// Summaries of an evaluation and the files `trailswarm eval` writes: JSON, Markdown (the paper's
// Table 1 layout), one CSV row per frame, and a PNG bar chart of success per sequence.
//
// Success of a run = successes / counted frames over all its sequences (frames with under 1%
// trail are not counted); mean and sample standard deviation over the runs, in percent.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/eval/evaluate.hpp"

namespace trailswarm::eval {

constexpr int kSettleFrames = 10, kRecoveryFrames = 15;

struct Stat {
  double mean = 0, std = 0;  // percent; std = 0 for a single run
};

struct SequenceSummary {
  int frames = 0;               // counted frames
  std::optional<Stat> success;  // none when no frame is counted
  double iou = 0;               // mean over the counted frames of every run
  // Frames of every run under 1% trail after the first kSettleFrames of their view, and of
  // those the false alarms (with a blob).
  int empty_frames = 0, false_alarms = 0;
};

// Presence from the confidence: the threshold that keeps a share of the trail frames (confidence
// at or above it) and the share of the empty frames it keeps too.
struct PresenceCut {
  int keep_percent = 0;  // the share of the trail frames asked for
  float threshold = 0;
  double trail_kept_percent = 0, empty_kept_percent = 0;
};
constexpr int kPresenceKeeps[] = {90, 95};

// The counted frames whose confidence lies in [lo, hi] (one decile of them) and their success.
struct ConfidenceBin {
  double lo = 0, hi = 0;
  int frames = 0;
  double success_percent = 0;
};

// Over the counted frames of every run, unless said otherwise.
struct VariantSummary {
  std::string label;
  Stat success;
  Stat iou;                     // region IoU with the trail: mean per run, then over runs
  double precision = 0;         // mean share of the region on the trail (0 without a region)
  double coverage_median = 0;   // share of the trail under the blob, percent (0 without a blob)
  double heading_median = 0;    // heading error, degrees (frames whose trail has a heading)
  double heading_within10 = 0;  // of those, percent with an error of at most 10 degrees
  int frames = 0;               // counted frames per run
  int uncounted = 0;            // frames per run with under 1% trail
  // Of the uncounted frames after the first kSettleFrames of their view, those with a blob.
  double false_alarm_percent = 0;
  // Presence from a cold start, over the frames after the first kSettleFrames of their view of
  // every run (as for false alarms): the counted ones ("trail frames") and those under 1% trail
  // ("empty frames"); of the trail frames, those with a trail reported (a blob); and the
  // confidence thresholds of kPresenceKeeps (none without a confidence or either kind of frame).
  int settled_trail = 0, settled_empty = 0;
  double reported_percent = 0;
  std::vector<PresenceCut> presence;
  // Views with a trail that follow a cut (protocol cut): how many, the median of the frames
  // until the first success (views without one count as their length), and the share of those
  // views with a success within kRecoveryFrames.
  int returns = 0;
  double recovery_median = 0, recovered_percent = 0;
  double no_blob_percent = 0;  // of counted frames, those without a blob
  double inside_percent = 0;   // mean share of the blob on the trail (counted frames with one)
  double centroid_error_percent = 0;  // mean centroid error, percent of the frame width
  // Mean per map (kEvidenceMaps) of its mass on the trail over its total, and the trail's mean
  // share of the map area; NaN for methods without maps.
  std::array<double, kEvidenceMaps.size()> evidence{};
  double trail_share = 0;
  // The counted frames of every run sorted by confidence and cut into ten groups of equal size
  // (ties split by frame order), lowest first; empty for methods without a confidence.
  std::vector<ConfidenceBin> confidence_deciles;
  std::vector<SequenceSummary> per_sequence;
};

std::vector<VariantSummary> summarise(const Results& results);

// The redtail: check, per still (a sequence with a side) and method, over the runs: the side of
// the trail on each run's last frame, and over the frames after the first kSettleFrames, the
// share on the still's side and the share with a trail reported (a blob).
struct SideOutcome {
  std::string sequence;
  Side expected = Side::kCentre;
  std::vector<std::optional<Side>> last;  // per run; none: no centreline in the lower third
  double last_near_x = NAN;               // mean over the runs that have one (side.hpp)
  int settled = 0;                        // frames of every run
  double on_side_percent = 0, reported_percent = 0;
};
struct SideSummary {
  std::string label;
  std::vector<SideOutcome> stills;
  int stills_on_side = 0;  // stills whose every run ends on the still's side
  double on_side_percent = 0, reported_percent = 0;  // over every still's settled frames
};
std::vector<SideSummary> summarise_sides(const Results& results);

// What the report says about how it was made.
struct ReportInfo {
  std::string command, dataset, protocol, selector;
  int seed = 0;
};

// Each throws std::runtime_error naming the file when it cannot be written.
void write_json(const std::filesystem::path& file, const ReportInfo& info, const Results& results,
                const std::vector<VariantSummary>& summaries);
void write_markdown(const std::filesystem::path& file, const ReportInfo& info,
                    const Results& results, const std::vector<VariantSummary>& summaries);
void write_frames_csv(const std::filesystem::path& file, const Results& results);
// The redtail: check's report: its tables (Markdown) or every figure (JSON).
void write_side_json(const std::filesystem::path& file, const ReportInfo& info,
                     const Results& results, const std::vector<SideSummary>& sides);
void write_side_markdown(const std::filesystem::path& file, const ReportInfo& info,
                         const Results& results, const std::vector<SideSummary>& sides);
void write_plot(const std::filesystem::path& file, const Results& results,
                const std::vector<VariantSummary>& summaries);
// Success against blob coverage, one labelled point per variant (with --sweep
// output.threshold=..., the trade-off a user chooses the blob threshold from).
void write_tradeoff_plot(const std::filesystem::path& file,
                         const std::vector<VariantSummary>& summaries);

// The summary table (one row per variant) as Markdown, also printed by the command; and the
// evidence table (mass on the trail per map) for the variants that have maps.
std::string summary_table(const std::vector<VariantSummary>& summaries);
std::string evidence_table(const std::vector<VariantSummary>& summaries);
// Success per confidence decile, one row per variant that has a confidence.
std::string confidence_table(const std::vector<VariantSummary>& summaries);
// Presence side by side: trail reported on trail frames, false alarms on empty frames, and the
// empty frames the confidence keeps at kPresenceKeeps of the trail frames.
std::string presence_table(const std::vector<VariantSummary>& summaries);
// Per sequence with empty frames, each variant's false alarms: percent (frames, every run).
std::string false_alarm_table(const Results& results, const std::vector<VariantSummary>& summaries);
// The redtail: check: one row per still and method, then one per method.
std::string side_table(const std::vector<SideSummary>& sides);

}  // namespace trailswarm::eval
