#include "tools/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += format("\\u%04x", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out + "\"";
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

}  // namespace

std::vector<VariantSummary> summarise(const Results& results) {
  std::vector<VariantSummary> summaries;
  for (std::size_t v = 0; v < results.variants.size(); ++v) {
    VariantSummary summary;
    summary.label = results.variants[v];
    std::vector<double> run_rates;
    long long with_blob = 0, counted_all = 0, uncounted_all = 0, alarms = 0, with_error = 0;
    double inside = 0, error = 0;
    for (int r = 0; r < results.runs; ++r) {
      int counted = 0, successes = 0, uncounted = 0;
      for (std::size_t s = 0; s < results.sequences.size(); ++s) {
        for (const FrameOutcome& o : results.unit(s, v, r)) {
          if (!o.counted) {
            ++uncounted;
            alarms += o.found;
            continue;
          }
          ++counted;
          successes += o.success;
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
      summary.frames = counted;
      summary.uncounted = uncounted;
      counted_all += counted;
      uncounted_all += uncounted;
    }
    summary.success = statistics(run_rates);
    summary.false_alarm_percent = uncounted_all ? 100.0 * alarms / uncounted_all : 0.0;
    summary.no_blob_percent = counted_all ? 100.0 * (counted_all - with_blob) / counted_all : 0.0;
    summary.inside_percent = with_blob ? 100.0 * inside / with_blob : 0.0;
    summary.centroid_error_percent = with_error ? 100.0 * error / with_error : 0.0;
    for (std::size_t s = 0; s < results.sequences.size(); ++s) {
      SequenceSummary sequence;
      std::vector<double> rates;
      for (int r = 0; r < results.runs; ++r) {
        int counted = 0, successes = 0;
        for (const FrameOutcome& o : results.unit(s, v, r)) {
          counted += o.counted;
          successes += o.success;
        }
        sequence.frames = counted;
        if (counted) rates.push_back(100.0 * successes / counted);
      }
      if (!rates.empty()) sequence.success = statistics(rates);
      summary.per_sequence.push_back(sequence);
    }
    summaries.push_back(std::move(summary));
  }
  return summaries;
}

std::string summary_table(const std::vector<VariantSummary>& summaries) {
  std::ostringstream out;
  out << "| method | success % (mean ± std) | counted frames | no blob % | blob on trail % | "
         "centroid error % of width | uncounted frames | false alarms % |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const VariantSummary& s : summaries)
    out << "| " << s.label << " | " << mean_std(s.success) << " | " << s.frames << " | "
        << format("%.1f", s.no_blob_percent) << " | " << format("%.1f", s.inside_percent) << " | "
        << format("%.1f", s.centroid_error_percent) << " | " << s.uncounted << " | "
        << format("%.1f", s.false_alarm_percent) << " |\n";
  return out.str();
}

void write_json(const std::filesystem::path& file, const ReportInfo& info, const Results& results,
                const std::vector<VariantSummary>& summaries) {
  std::ofstream out = open_output(file);
  out << "{\n  \"command\": " << json_string(info.command)
      << ",\n  \"dataset\": " << json_string(info.dataset)
      << ",\n  \"protocol\": " << json_string(info.protocol)
      << ",\n  \"selector\": " << json_string(info.selector) << ",\n  \"seed\": " << info.seed
      << ",\n  \"runs\": " << results.runs << ",\n  \"sequences\": " << results.sequences.size()
      << ",\n  \"wall_seconds\": " << format("%.1f", results.seconds) << ",\n  \"methods\": {";
  for (std::size_t v = 0; v < summaries.size(); ++v) {
    const VariantSummary& s = summaries[v];
    out << (v ? "," : "") << "\n    " << json_string(s.label) << ": {"
        << "\"success_mean\": " << format("%.4f", s.success.mean)
        << ", \"success_std\": " << format("%.4f", s.success.std) << ", \"frames\": " << s.frames
        << ", \"uncounted_frames\": " << s.uncounted
        << ", \"false_alarm_percent\": " << format("%.4f", s.false_alarm_percent)
        << ", \"no_blob_percent\": " << format("%.4f", s.no_blob_percent)
        << ", \"inside_percent\": " << format("%.4f", s.inside_percent)
        << ", \"centroid_error_percent\": " << format("%.4f", s.centroid_error_percent)
        << ",\n      \"per_sequence\": [";
    for (std::size_t i = 0; i < s.per_sequence.size(); ++i) {
      const SequenceSummary& q = s.per_sequence[i];
      out << (i ? "," : "") << "\n        {\"name\": " << json_string(results.sequences[i])
          << ", \"frames\": " << q.frames
          << ", \"success_mean\": " << (q.success ? format("%.4f", q.success->mean) : "null")
          << ", \"success_std\": " << (q.success ? format("%.4f", q.success->std) : "null") << "}";
    }
    out << "]}";
  }
  out << "\n  }\n}\n";
  check_written(out, file);
}

void write_markdown(const std::filesystem::path& file, const ReportInfo& info,
                    const Results& results, const std::vector<VariantSummary>& summaries) {
  std::ofstream out = open_output(file);
  out << "# trailswarm eval: " << info.protocol << " protocol on " << info.dataset << "\n\n"
      << "`" << info.command << "`\n\n"
      << "Selector `" << info.selector << "`: " << results.sequences.size() << " sequences; "
      << results.runs << " run(s) per method, detector seeds " << info.seed << " to "
      << info.seed + results.runs - 1 << "; wall time " << format("%.0f", results.seconds)
      << " s.\n\n"
      << summary_table(summaries)
      << "\n## Per sequence (success %, mean ± std over runs; the paper's Table 1 layout)\n\n"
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
      out << " " << (success ? mean_std(*success) : "—") << " |";
    }
    out << "\n";
  }
  out << "| **all** | " << summaries.front().frames << " |";
  for (const VariantSummary& s : summaries) out << " **" << mean_std(s.success) << "** |";
  out << "\n";
  check_written(out, file);
}

void write_frames_csv(const std::filesystem::path& file, const Results& results) {
  std::ofstream out = open_output(file);
  out << "sequence,frame,method,run,counted,success,found,inside_fraction,blob_area,cx,cy,"
         "centroid_error\n";
  char row[160];
  for (std::size_t s = 0; s < results.sequences.size(); ++s)
    for (std::size_t v = 0; v < results.variants.size(); ++v)
      for (int r = 0; r < results.runs; ++r) {
        const auto& unit = results.unit(s, v, r);
        for (std::size_t t = 0; t < unit.size(); ++t) {
          const FrameOutcome& o = unit[t];
          std::snprintf(row, sizeof row, ",%zu,%s,%d,%d,%d,%d,%.4f,%.0f,%.1f,%.1f,%.4f\n", t,
                        results.variants[v].c_str(), r, o.counted, o.success, o.found,
                        o.inside_fraction, o.area, o.cx, o.cy, o.centroid_error);
          out << results.sequences[s] << row;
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

}  // namespace trailswarm::eval
