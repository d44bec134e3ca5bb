#include "tools/eval/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace trailswarm::eval {
namespace {

Stat statistics(const std::vector<double>& values) {
  Stat s;
  for (double v : values) s.mean += v / values.size();
  if (values.size() > 1) {
    double sum = 0;
    for (double v : values) sum += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(sum / (values.size() - 1));
  }
  return s;
}

std::string format(const char* pattern, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, value);
  return buf;
}

std::string mean_std(const Stat& s, const char* plus_minus = " ± ") {
  return format("%.2f", s.mean) + plus_minus + format("%.2f", s.std);
}

std::ofstream open_output(const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
  return out;
}

void check_written(std::ofstream& out, const std::filesystem::path& file) {
  out.close();
  if (!out) throw std::runtime_error("writing '" + file.string() + "' failed");
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  if (values.size() % 2) return *middle;
  return 0.5 * (*middle + *std::max_element(values.begin(), middle));
}

std::vector<ConfidenceBin> confidence_deciles(std::vector<std::pair<float, bool>> frames) {
  std::vector<ConfidenceBin> bins;
  if (frames.size() < 10) return bins;
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t d = 0; d < 10; ++d) {
    const std::size_t first = d * frames.size() / 10, end = (d + 1) * frames.size() / 10;
    ConfidenceBin bin{frames[first].first, frames[end - 1].first, static_cast<int>(end - first)};
    const auto successes = std::count_if(frames.begin() + first, frames.begin() + end,
                                         [](const auto& f) { return f.second; });
    bin.success_percent = 100.0 * successes / bin.frames;
    bins.push_back(bin);
  }
  return bins;
}

// Confidences of the trail and the empty frames -> the cuts of kPresenceKeeps.
std::vector<PresenceCut> presence_cuts(std::vector<float> trail, const std::vector<float>& empty) {
  std::vector<PresenceCut> cuts;
  if (trail.empty() || empty.empty()) return cuts;
  std::sort(trail.begin(), trail.end(), std::greater<>());
  const auto share_at_least = [](const std::vector<float>& values, float threshold) {
    return 100.0 *
           std::count_if(values.begin(), values.end(), [&](float v) { return v >= threshold; }) /
           values.size();
  };
  for (const int keep : kPresenceKeeps) {
    // The smallest threshold's rank that keeps at least keep% of the trail frames.
    const std::size_t rank = (keep * trail.size() + 99) / 100 - 1;
    const float threshold = trail[rank];
    cuts.push_back(
        {keep, threshold, share_at_least(trail, threshold), share_at_least(empty, threshold)});
  }
  return cuts;
}

// What every report says about how it was made.
nlohmann::json report_json(const ReportInfo& info, const Results& results) {
  return {{"command", info.command},
          {"dataset", info.dataset},
          {"protocol", info.protocol},
          {"selector", info.selector},
          {"seed", info.seed},
          {"runs", results.runs},
          {"sequences", results.sequences.size()},
          {"wall_seconds", results.seconds}};
}

std::string markdown_heading(const ReportInfo& info, const Results& results) {
  return "# trailswarm eval: " + info.protocol + " protocol on " + info.dataset + "\n\n`" +
         info.command + "`\n\nSelector `" + info.selector +
         "`: " + std::to_string(results.sequences.size()) + " sequences; " +
         std::to_string(results.runs) + " run(s) per method, detector seeds " +
         std::to_string(info.seed) + " to " + std::to_string(info.seed + results.runs - 1) +
         "; wall time " + format("%.0f", results.seconds) + " s.\n\n";
}

void write_json_file(const std::filesystem::path& file, const nlohmann::json& report) {
  std::ofstream out = open_output(file);
  // Invalid UTF-8 in a name is replaced rather than thrown on.
  out << report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  check_written(out, file);
}

// "right ×5", "right ×3, none ×2": how many runs ended on each side.
std::string side_counts(const std::vector<std::optional<Side>>& sides) {
  std::string text;
  for (const std::optional<Side> side : {std::optional(Side::kLeft), std::optional(Side::kCentre),
                                         std::optional(Side::kRight), std::optional<Side>()}) {
    const auto n = std::count(sides.begin(), sides.end(), side);
    if (n)
      text += (text.empty() ? "" : ", ") + std::string(side ? side_name(*side) : "none") + " ×" +
              std::to_string(n);
  }
  return text;
}

std::string percent_or_dash(long long part, long long whole) {
  return whole ? format("%.1f", 100.0 * part / whole) : "—";
}

}  // namespace

std::vector<VariantSummary> summarise(const Results& results) {
  std::vector<VariantSummary> summaries;
  for (std::size_t v = 0; v < results.variants.size(); ++v) {
    VariantSummary summary;
    summary.label = results.variants[v];
    std::vector<double> run_rates, run_ious, coverages, heading_errors, recoveries;
    std::vector<std::pair<float, bool>> confident;  // (confidence, success) of counted frames
    std::vector<float> trail_confidences, empty_confidences;  // of the settled frames
    long long with_blob = 0, counted_all = 0, alarms = 0, settled = 0, with_error = 0;
    long long settled_trail = 0, reported = 0;
    long long with_evidence = 0;
    double inside = 0, error = 0, precision = 0, trail_share = 0;
    std::array<double, kEvidenceMaps.size()> evidence{};
    std::array<long long, kEvidenceMaps.size()> evidence_frames{};
    for (int r = 0; r < results.runs; ++r) {
      int counted = 0, successes = 0, uncounted = 0;
      double iou = 0;
      for (std::size_t s = 0; s < results.sequences.size(); ++s) {
        const std::vector<FrameOutcome>& unit = results.unit(s, v, r);
        for (std::size_t t = 1; t < unit.size(); ++t) {
          if (unit[t].view_frame != 0 || !unit[t].counted) continue;  // not a return to a trail
          std::size_t end = t + 1;
          while (end < unit.size() && unit[end].view_frame != 0) ++end;
          std::size_t first = t;
          while (first < end && !unit[first].success) ++first;
          recoveries.push_back(static_cast<double>(first - t));
        }
        for (const FrameOutcome& o : unit) {
          const bool settles = o.view_frame >= kSettleFrames;
          if (settles && !std::isnan(o.confidence))
            (o.counted ? trail_confidences : empty_confidences).push_back(o.confidence);
          if (!o.counted) {
            ++uncounted;
            if (settles) {
              ++settled;
              alarms += o.found;
            }
            continue;
          }
          ++counted;
          if (settles) {
            ++settled_trail;
            reported += o.found;
          }
          successes += o.success;
          iou += o.iou;
          if (!std::isnan(o.confidence)) confident.emplace_back(o.confidence, o.success);
          coverages.push_back(100.0 * o.coverage);
          if (!std::isnan(o.heading_error)) heading_errors.push_back(o.heading_error);
          precision += o.precision;
          if (!std::isnan(o.trail_share)) {
            ++with_evidence;
            trail_share += o.trail_share;
          }
          for (std::size_t m = 0; m < kEvidenceMaps.size(); ++m)
            if (!std::isnan(o.evidence[m])) {
              ++evidence_frames[m];
              evidence[m] += o.evidence[m];
            }
          if (!o.found) continue;
          ++with_blob;
          inside += o.inside_fraction;
          if (o.centroid_error >= 0) {
            ++with_error;
            error += o.centroid_error;
          }
        }
      }
      run_rates.push_back(counted ? 100.0 * successes / counted : 0.0);
      run_ious.push_back(counted ? iou / counted : 0.0);
      summary.frames = counted;
      summary.uncounted = uncounted;
      counted_all += counted;
    }
    summary.success = statistics(run_rates);
    summary.iou = statistics(run_ious);
    summary.precision = counted_all ? precision / counted_all : 0.0;
    summary.coverage_median = median(coverages);
    summary.heading_median = median(heading_errors);
    summary.heading_within10 =
        heading_errors.empty()
            ? 0.0
            : 100.0 * std::count_if(heading_errors.begin(), heading_errors.end(), [](double e) {
                return e <= 10;
              }) / heading_errors.size();
    summary.false_alarm_percent = settled ? 100.0 * alarms / settled : 0.0;
    summary.settled_trail = static_cast<int>(settled_trail);
    summary.settled_empty = static_cast<int>(settled);
    summary.reported_percent = settled_trail ? 100.0 * reported / settled_trail : 0.0;
    summary.presence = presence_cuts(std::move(trail_confidences), empty_confidences);
    summary.returns = static_cast<int>(recoveries.size());
    summary.recovery_median = median(recoveries);
    summary.recovered_percent =
        recoveries.empty()
            ? 0.0
            : 100.0 * std::count_if(recoveries.begin(), recoveries.end(), [](double f) {
                return f <= kRecoveryFrames;
              }) / recoveries.size();
    summary.no_blob_percent = counted_all ? 100.0 * (counted_all - with_blob) / counted_all : 0.0;
    summary.inside_percent = with_blob ? 100.0 * inside / with_blob : 0.0;
    summary.centroid_error_percent = with_error ? 100.0 * error / with_error : 0.0;
    for (std::size_t m = 0; m < kEvidenceMaps.size(); ++m)
      summary.evidence[m] = evidence_frames[m] ? evidence[m] / evidence_frames[m] : NAN;
    summary.trail_share = with_evidence ? trail_share / with_evidence : NAN;
    summary.confidence_deciles = confidence_deciles(std::move(confident));
    for (std::size_t s = 0; s < results.sequences.size(); ++s) {
      SequenceSummary sequence;
      std::vector<double> rates;
      double iou = 0;
      int counted_runs = 0;
      for (int r = 0; r < results.runs; ++r) {
        int counted = 0, successes = 0;
        for (const FrameOutcome& o : results.unit(s, v, r)) {
          counted += o.counted;
          successes += o.success;
          if (o.counted) iou += o.iou;
          if (!o.counted && o.view_frame >= kSettleFrames) {
            ++sequence.empty_frames;
            sequence.false_alarms += o.found;
          }
        }
        sequence.frames = counted;
        counted_runs += counted;
        if (counted) rates.push_back(100.0 * successes / counted);
      }
      if (!rates.empty()) sequence.success = statistics(rates);
      sequence.iou = counted_runs ? iou / counted_runs : 0.0;
      summary.per_sequence.push_back(sequence);
    }
    summaries.push_back(std::move(summary));
  }
  return summaries;
}

std::string summary_table(const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| method | success % (mean ± std) | region IoU | region precision | heading error "
         "median ° | heading ≤ 10° % | blob coverage median % | no blob % | counted frames | "
         "false alarms % | recovery frames (median, % ≤ 15) |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const VariantSummary& s : summaries)
    out << "| " << s.label << " | " << mean_std(s.success) << " | " << format("%.3f", s.iou.mean)
        << " | " << format("%.3f", s.precision) << " | " << format("%.1f", s.heading_median)
        << " | " << format("%.1f", s.heading_within10) << " | " << format("%.2f", s.coverage_median)
        << " | " << format("%.1f", s.no_blob_percent) << " | " << s.frames << " | "
        << format("%.1f", s.false_alarm_percent) << " | "
        << (s.returns
                ? format("%.0f", s.recovery_median) + ", " + format("%.0f", s.recovered_percent) +
                      " (" + std::to_string(s.returns) + " returns)"
                : "—")
        << " |\n";
  return out.str();
}

std::string evidence_table(const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| method | trail area share |";
  for (const char* map : kEvidenceMaps) out << " " << map << " |";
  out << "\n|---|---:|";
  for (std::size_t m = 0; m < kEvidenceMaps.size(); ++m) out << "---:|";
  out << "\n";
  for (const VariantSummary& s : summaries) {
    if (std::isnan(s.trail_share)) continue;
    out << "| " << s.label << " | " << format("%.3f", s.trail_share) << " |";
    for (double e : s.evidence) out << " " << (std::isnan(e) ? "—" : format("%.3f", e)) << " |";
    out << "\n";
  }
  return out.str();
}

std::string confidence_table(const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| method |";
  for (int d = 1; d <= 10; ++d) out << " decile " << d << " |";
  out << "\n|---|";
  for (int d = 0; d < 10; ++d) out << "---:|";
  out << "\n";
  for (const VariantSummary& s : summaries) {
    if (s.confidence_deciles.empty()) continue;
    out << "| " << s.label << " |";
    for (const ConfidenceBin& bin : s.confidence_deciles)
      out << " " << format("%.1f", bin.success_percent) << " (" << format("%.2f", bin.lo) << "–"
          << format("%.2f", bin.hi) << ") |";
    out << "\n";
  }
  return out.str();
}

std::string presence_table(const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| method | trail frames | trail reported % | empty frames | false alarms % |";
  for (const int keep : kPresenceKeeps)
    out << " confidence keeping " << keep << "% of trail frames | empty frames kept % |";
  out << "\n|---|---:|---:|---:|---:|";
  for (std::size_t k = 0; k < std::size(kPresenceKeeps); ++k) out << "---:|---:|";
  out << "\n";
  for (const VariantSummary& s : summaries) {
    out << "| " << s.label << " | " << s.settled_trail << " | "
        << (s.settled_trail ? format("%.1f", s.reported_percent) : "—") << " | " << s.settled_empty
        << " | " << (s.settled_empty ? format("%.1f", s.false_alarm_percent) : "—") << " |";
    for (std::size_t k = 0; k < std::size(kPresenceKeeps); ++k) {
      if (k < s.presence.size())
        out << " ≥ " << format("%.4f", s.presence[k].threshold) << " ("
            << format("%.1f", s.presence[k].trail_kept_percent) << "%) | "
            << format("%.1f", s.presence[k].empty_kept_percent) << " |";
      else
        out << " — | — |";
    }
    out << "\n";
  }
  return out.str();
}

std::string false_alarm_table(const Results& results,
                              const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| sequence | empty frames |";
  for (const VariantSummary& s : summaries) out << " " << s.label << " |";
  out << "\n|---|---:|";
  for (std::size_t v = 0; v < summaries.size(); ++v) out << "---:|";
  out << "\n";
  for (std::size_t i = 0; i < results.sequences.size(); ++i) {
    const int empty = summaries.front().per_sequence[i].empty_frames;
    if (!empty) continue;
    out << "| " << results.sequences[i] << " | " << empty << " |";
    for (const VariantSummary& s : summaries) {
      const int alarms = s.per_sequence[i].false_alarms;
      out << " " << percent_or_dash(alarms, empty) << " (" << alarms << ") |";
    }
    out << "\n";
  }
  return out.str();
}

void write_json(const std::filesystem::path& file, const ReportInfo& info, const Results& results,
                const std::vector<VariantSummary>& summaries) {
  // NaN (no value) is written as null.
  auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  nlohmann::json methods = nlohmann::json::object();
  for (const VariantSummary& s : summaries) {
    nlohmann::json per_sequence = nlohmann::json::array();
    for (std::size_t i = 0; i < s.per_sequence.size(); ++i) {
      const SequenceSummary& q = s.per_sequence[i];
      per_sequence.push_back({{"name", results.sequences[i]},
                              {"frames", q.frames},
                              {"success_mean", q.success ? number(q.success->mean) : nullptr},
                              {"success_std", q.success ? number(q.success->std) : nullptr},
                              {"iou", q.iou},
                              {"empty_frames", q.empty_frames},
                              {"false_alarm_frames", q.false_alarms}});
    }
    nlohmann::json evidence = nlohmann::json::object();
    for (std::size_t m = 0; m < kEvidenceMaps.size(); ++m)
      evidence[kEvidenceMaps[m]] = number(s.evidence[m]);
    evidence["trail_area_share"] = number(s.trail_share);
    nlohmann::json deciles = nlohmann::json::array();
    for (const ConfidenceBin& bin : s.confidence_deciles)
      deciles.push_back({{"confidence_min", bin.lo},
                         {"confidence_max", bin.hi},
                         {"frames", bin.frames},
                         {"success_percent", bin.success_percent}});
    nlohmann::json presence = nlohmann::json::array();
    for (const PresenceCut& cut : s.presence)
      presence.push_back({{"keep_trail_percent", cut.keep_percent},
                          {"confidence_threshold", cut.threshold},
                          {"trail_kept_percent", cut.trail_kept_percent},
                          {"empty_kept_percent", cut.empty_kept_percent}});
    methods[s.label] = {{"success_mean", s.success.mean},
                        {"success_std", s.success.std},
                        {"iou_mean", s.iou.mean},
                        {"iou_std", s.iou.std},
                        {"precision", s.precision},
                        {"coverage_median_percent", s.coverage_median},
                        {"heading_error_median_deg", s.heading_median},
                        {"heading_within_10deg_percent", s.heading_within10},
                        {"frames", s.frames},
                        {"uncounted_frames", s.uncounted},
                        {"false_alarm_percent", s.false_alarm_percent},
                        {"settled_trail_frames", s.settled_trail},
                        {"settled_empty_frames", s.settled_empty},
                        {"trail_reported_percent", s.reported_percent},
                        {"presence", presence},
                        {"returns", s.returns},
                        {"recovery_median_frames", s.recovery_median},
                        {"recovered_within_15_percent", s.recovered_percent},
                        {"no_blob_percent", s.no_blob_percent},
                        {"inside_percent", s.inside_percent},
                        {"centroid_error_percent", s.centroid_error_percent},
                        {"evidence", evidence},
                        {"confidence_deciles", deciles},
                        {"per_sequence", per_sequence}};
  }
  nlohmann::json report = report_json(info, results);
  report["methods"] = methods;
  write_json_file(file, report);
}

void write_markdown(const std::filesystem::path& file, const ReportInfo& info,
                    const Results& results, const std::vector<VariantSummary>& summaries) {
  std::ofstream out = open_output(file);
  out << markdown_heading(info, results) << summary_table(summaries)
      << "\n## Presence from a cold start (frames after the first " << kSettleFrames
      << " of their view, every run; trail frames: at least 1% trail, empty frames: under 1%)\n\n"
      << presence_table(summaries)
      << "\n## Evidence: each map's mass on the trail over its total\n\n"
      << evidence_table(summaries)
      << "\n## Success per confidence decile (counted frames; in brackets the decile's "
         "confidence range)\n\n"
      << confidence_table(summaries)
      << "\n## Per sequence (success %, mean ± std over runs, the paper's Table 1 layout; then "
         "region IoU)\n\n"
      << "| sequence | frames |";
  for (const VariantSummary& s : summaries) out << " " << s.label << " |";
  out << "\n|---|---:|";
  for (std::size_t v = 0; v < summaries.size(); ++v) out << "---:|";
  out << "\n";
  for (std::size_t i = 0; i < results.sequences.size(); ++i) {
    out << "| " << results.sequences[i] << " | " << summaries.front().per_sequence[i].frames
        << " |";
    for (const VariantSummary& s : summaries) {
      const auto& success = s.per_sequence[i].success;
      out << " " << (success ? mean_std(*success) : "—") << " / "
          << format("%.2f", s.per_sequence[i].iou) << " |";
    }
    out << "\n";
  }
  out << "| **all** | " << summaries.front().frames << " |";
  for (const VariantSummary& s : summaries)
    out << " **" << mean_std(s.success) << " / " << format("%.2f", s.iou.mean) << "** |";
  out << "\n";
  if (summaries.front().settled_empty)
    out << "\n## False alarms per sequence (% of its empty frames after the first " << kSettleFrames
        << ", every run; in brackets the frames)\n\n"
        << false_alarm_table(results, summaries);
  check_written(out, file);
}

std::vector<SideSummary> summarise_sides(const Results& results) {
  std::vector<SideSummary> summaries;
  for (std::size_t v = 0; v < results.variants.size(); ++v) {
    SideSummary summary;
    summary.label = results.variants[v];
    long long settled = 0, on_side = 0, reported = 0;
    for (std::size_t s = 0; s < results.sequences.size(); ++s) {
      if (s >= results.sides.size() || !results.sides[s]) continue;
      SideOutcome still;
      still.sequence = results.sequences[s];
      still.expected = *results.sides[s];
      double near_x = 0;
      int near_runs = 0, still_on_side = 0, still_reported = 0;
      for (int r = 0; r < results.runs; ++r) {
        const std::vector<FrameOutcome>& unit = results.unit(s, v, r);
        if (unit.empty()) continue;
        still.last.push_back(side_at(unit.back().near_x));
        if (!std::isnan(unit.back().near_x)) {
          near_x += unit.back().near_x;
          ++near_runs;
        }
        for (const FrameOutcome& o : unit) {
          if (o.view_frame < kSettleFrames) continue;
          ++still.settled;
          still_on_side += side_at(o.near_x) == still.expected;
          still_reported += o.found;
        }
      }
      if (near_runs) still.last_near_x = near_x / near_runs;
      if (still.settled) {
        still.on_side_percent = 100.0 * still_on_side / still.settled;
        still.reported_percent = 100.0 * still_reported / still.settled;
      }
      summary.stills_on_side +=
          !still.last.empty() && std::all_of(still.last.begin(), still.last.end(),
                                             [&](auto side) { return side == still.expected; });
      settled += still.settled;
      on_side += still_on_side;
      reported += still_reported;
      summary.stills.push_back(std::move(still));
    }
    if (settled) {
      summary.on_side_percent = 100.0 * on_side / settled;
      summary.reported_percent = 100.0 * reported / settled;
    }
    summaries.push_back(std::move(summary));
  }
  return summaries;
}

std::string side_table(const std::vector<SideSummary>& sides) {
  std::ostringstream out;
  out << "| still | side (labels) | method | last frame's side (runs) | near x, last frame | "
         "frames on the side % | trail reported % |\n"
         "|---|---|---|---|---:|---:|---:|\n";
  const std::size_t stills = sides.empty() ? 0 : sides.front().stills.size();
  for (std::size_t i = 0; i < stills; ++i)
    for (const SideSummary& summary : sides) {
      const SideOutcome& s = summary.stills[i];
      const bool settled = s.settled > 0;
      out << "| " << s.sequence << " | " << side_name(s.expected) << " | " << summary.label << " | "
          << side_counts(s.last) << " | "
          << (std::isnan(s.last_near_x) ? "—" : format("%.2f", s.last_near_x)) << " | "
          << (settled ? format("%.1f", s.on_side_percent) : "—") << " | "
          << (settled ? format("%.1f", s.reported_percent) : "—") << " |\n";
    }
  out << "\n| method | stills on their side (every run's last frame) | frames on the side % | "
         "trail reported % |\n|---|---:|---:|---:|\n";
  for (const SideSummary& summary : sides)
    out << "| " << summary.label << " | " << summary.stills_on_side << " of " << stills << " | "
        << format("%.1f", summary.on_side_percent) << " | "
        << format("%.1f", summary.reported_percent) << " |\n";
  return out.str();
}

void write_side_json(const std::filesystem::path& file, const ReportInfo& info,
                     const Results& results, const std::vector<SideSummary>& sides) {
  auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  nlohmann::json methods = nlohmann::json::object();
  for (const SideSummary& summary : sides) {
    nlohmann::json stills = nlohmann::json::array();
    for (const SideOutcome& s : summary.stills) {
      nlohmann::json last = nlohmann::json::array();
      for (const std::optional<Side> side : s.last)
        last.push_back(side ? nlohmann::json(side_name(*side)) : nlohmann::json());
      stills.push_back({{"name", s.sequence},
                        {"side", side_name(s.expected)},
                        {"last_frame_sides", last},
                        {"last_frame_near_x", number(s.last_near_x)},
                        {"settled_frames", s.settled},
                        {"on_side_percent", s.on_side_percent},
                        {"trail_reported_percent", s.reported_percent}});
    }
    methods[summary.label] = {{"stills_on_side", summary.stills_on_side},
                              {"on_side_percent", summary.on_side_percent},
                              {"trail_reported_percent", summary.reported_percent},
                              {"stills", stills}};
  }
  nlohmann::json report = report_json(info, results);
  report["settle_frames"] = kSettleFrames;
  report["methods"] = methods;
  write_json_file(file, report);
}

void write_side_markdown(const std::filesystem::path& file, const ReportInfo& info,
                         const Results& results, const std::vector<SideSummary>& sides) {
  std::ofstream out = open_output(file);
  out << markdown_heading(info, results)
      << "The trail's side (left, centre or right: its centreline's mean x over the lower third of "
         "the rows, centre within the middle quarter of the width) against the side the labels "
         "give; frames on the side and trail reported: over the frames after the first "
      << kSettleFrames << " of every run, from a cold start.\n\n"
      << side_table(sides);
  check_written(out, file);
}

void write_frames_csv(const std::filesystem::path& file, const Results& results) {
  std::ofstream out = open_output(file);
  out << "sequence,frame,method,run,counted,success,found,inside_fraction,blob_area,cx,cy,"
         "centroid_error,iou,precision,coverage,heading,trail_heading,heading_error,confidence";
  for (const char* cue : kPresenceCues) out << ",cue_" << cue;
  out << ",near_x\n";
  char row[400];
  for (std::size_t s = 0; s < results.sequences.size(); ++s)
    for (std::size_t v = 0; v < results.variants.size(); ++v)
      for (int r = 0; r < results.runs; ++r) {
        const auto& unit = results.unit(s, v, r);
        for (std::size_t t = 0; t < unit.size(); ++t) {
          const FrameOutcome& o = unit[t];
          std::snprintf(row, sizeof row,
                        ",%zu,%s,%d,%d,%d,%d,%.4f,%.0f,%.1f,%.1f,%.4f,%.4f,%.4f,%.5f,%.3f,%.3f,"
                        "%.3f,%.4f",
                        t, results.variants[v].c_str(), r, o.counted, o.success, o.found,
                        o.inside_fraction, o.area, o.cx, o.cy, o.centroid_error, o.iou, o.precision,
                        o.coverage, o.heading, o.trail_heading, o.heading_error, o.confidence);
          out << results.sequences[s] << row;
          for (float cue : o.trail_cues) {
            std::snprintf(row, sizeof row, ",%.4f", cue);
            out << row;
          }
          std::snprintf(row, sizeof row, ",%.4f\n", o.near_x);
          out << row;
        }
      }
  check_written(out, file);
}

void write_plot(const std::filesystem::path& file, const Results& results,
                const std::vector<VariantSummary>& summaries) {
  static const cv::Scalar kColours[] = {{40, 40, 220},  {220, 120, 30}, {60, 170, 60},
                                        {180, 60, 180}, {30, 170, 200}, {120, 120, 120}};
  const int n = static_cast<int>(results.sequences.size());
  const int m = static_cast<int>(summaries.size());
  const int bar = std::clamp(1600 / std::max(1, n * m), 1, 12), gap = std::max(1, bar);
  const int left = 50, top = 20, plot_h = 300, legend = 22 * m + 20;
  const int width = std::max(600, left + n * (m * bar + gap) + 20);
  cv::Mat image(top + plot_h + 30 + legend, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto y_of = [&](double percent) { return top + cvRound(plot_h * (1 - percent / 100)); };
  for (int p = 0; p <= 100; p += 25) {
    cv::line(image, {left, y_of(p)}, {width - 10, y_of(p)}, cv::Scalar(220, 220, 220));
    cv::putText(image, std::to_string(p), {5, y_of(p) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
  }
  for (int s = 0; s < n; ++s)
    for (int v = 0; v < m; ++v)
      if (const auto& success = summaries[v].per_sequence[s].success) {
        const int x = left + s * (m * bar + gap) + v * bar;
        cv::rectangle(image, cv::Point(x, y_of(success->mean)), cv::Point(x + bar - 1, y_of(0)),
                      kColours[v % 6], cv::FILLED);
      }
  cv::putText(image, "success % per sequence (" + std::to_string(n) + " sequences, in order)",
              {left, top + plot_h + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  for (int v = 0; v < m; ++v) {
    const int y = top + plot_h + 40 + 22 * v;
    cv::rectangle(image, cv::Point(left, y), cv::Point(left + 14, y + 14), kColours[v % 6],
                  cv::FILLED);
    cv::putText(image, summaries[v].label + ": " + mean_std(summaries[v].success, " +- ") + " %",
                {left + 22, y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  }
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), image))
    throw std::runtime_error("cannot write '" + file.string() + "'");
}

void write_tradeoff_plot(const std::filesystem::path& file,
                         const std::vector<VariantSummary>& summaries) {
  const int left = 60, top = 20, size = 400, legend = 22 * static_cast<int>(summaries.size()) + 20;
  // Wide enough for the legend's lines.
  cv::Mat image(top + size + 50 + legend, left + size + 300, CV_8UC3, cv::Scalar(255, 255, 255));
  double largest = 0;
  for (const VariantSummary& s : summaries) largest = std::max(largest, s.coverage_median);
  double max_coverage = 1;  // the smallest of 1, 2, 5, 10, 20, ... that holds every point
  for (int i = 0; max_coverage < largest; ++i) max_coverage *= i % 3 == 1 ? 2.5 : 2;
  auto point = [&](const VariantSummary& s) {
    return cv::Point(left + cvRound(size * s.coverage_median / max_coverage),
                     top + cvRound(size * (1 - s.success.mean / 100)));
  };
  const cv::Scalar grey(220, 220, 220), black(0, 0, 0);
  for (int i = 0; i <= 4; ++i) {
    const int y = top + size * i / 4, x = left + size * i / 4;
    cv::line(image, {left, y}, {left + size, y}, grey);
    cv::line(image, {x, top}, {x, top + size}, grey);
    cv::putText(image, std::to_string(100 - 25 * i), {5, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black);
    cv::putText(image, format("%g", max_coverage * i / 4), {x - 8, top + size + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black);
  }
  cv::putText(image, "success % against blob coverage median % of the trail",
              {left, top + size + 40}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black);
  for (std::size_t v = 0; v < summaries.size(); ++v) {
    const cv::Point p = point(summaries[v]);
    if (v > 0) cv::line(image, point(summaries[v - 1]), p, grey, 1, cv::LINE_AA);
    cv::circle(image, p, 4, cv::Scalar(40, 40, 220), cv::FILLED, cv::LINE_AA);
    cv::putText(image, std::to_string(v + 1), p + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                black);
    cv::putText(image,
                std::to_string(v + 1) + ": " + summaries[v].label + " (" +
                    mean_std(summaries[v].success, " +- ") + " %, coverage " +
                    format("%.2f", summaries[v].coverage_median) + " %)",
                {left, top + size + 60 + 22 * static_cast<int>(v)}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                black);
  }
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), image))
    throw std::runtime_error("cannot write '" + file.string() + "'");
}

}  // namespace trailswarm::eval
