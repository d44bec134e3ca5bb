#include <trailswarm/config.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "core/config_text.hpp"

namespace trailswarm {
namespace {

// A row of the table, with the two operations the public ParamInfo does not expose.
struct Row {
  ParamInfo info;
  std::function<void(const TextNode&, Config&)> read;  // type-checks, then stores
  std::function<void(const Config&)> check;            // range check, throws
};

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw ConfigError("config key '" + key + "': " + what);
}

template <typename T>
std::string format_number(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, end);
    if (s.find_first_of(".en") == std::string::npos) s += ".0";
    return s;
  } else {
    return std::to_string(v);
  }
}

bool is_plain_scalar(const TextNode& n) {
  return n.kind == TextNode::Kind::kScalar && !n.quoted;
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// An unquoted YAML 1.2 core-schema (or JSON) number, .inf and .nan included; nullopt otherwise.
std::optional<double> real_value(const TextNode& n, const std::string& key) {
  if (!is_plain_scalar(n)) return std::nullopt;
  std::string_view t = n.text;
  const bool negative = !t.empty() && t[0] == '-';
  const bool signed_text = !t.empty() && (t[0] == '-' || t[0] == '+');
  if (signed_text) t.remove_prefix(1);
  if (t == ".inf" || t == ".Inf" || t == ".INF")
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  if (!signed_text && (t == ".nan" || t == ".NaN" || t == ".NAN"))
    return std::numeric_limits<double>::quiet_NaN();
  std::size_t i = 0, digits = 0;
  for (; i < t.size() && is_digit(t[i]); ++i) ++digits;
  if (i < t.size() && t[i] == '.')
    for (++i; i < t.size() && is_digit(t[i]); ++i) ++digits;
  if (digits == 0) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    if (++i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    const std::size_t from = i;
    for (; i < t.size() && is_digit(t[i]); ++i) {
    }
    if (i == from) return std::nullopt;
  }
  if (i != t.size()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(key, "number '" + n.text + "' out of range");
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return negative ? -v : v;
}

template <typename T>
T read_number(const TextNode& node, const std::string& key) {
  if constexpr (std::is_floating_point_v<T>) {
    const std::optional<double> v = real_value(node, key);
    if (!v) fail(key, "expected a number");
    if (!std::isfinite(*v)) fail(key, "must be finite (got NaN or infinity)");
    return static_cast<T>(*v);
  } else {
    std::string_view t = node.text;
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    long long v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (!is_plain_scalar(node) || t.empty() || ec == std::errc::invalid_argument ||
        end != t.data() + t.size())
      fail(key, "expected an integer");
    if (ec == std::errc::result_out_of_range || v < std::numeric_limits<T>::min() ||
        v > std::numeric_limits<T>::max())
      fail(key, "integer " + node.text + " out of range");
    return static_cast<T>(v);
  }
}

template <typename T, typename Access>
Row number(std::string key, Access access, T lo, T hi, const char* tag, const char* desc) {
  // (appended, not "[" + ...: GCC 12's -Wrestrict false positive on operator+(const char*, &&))
  std::string range = "[";
  range += format_number(lo) + ", " + format_number(hi) + "]";
  return Row{{key, std::is_floating_point_v<T> ? "float" : "int", range, tag, desc,
              [access](const Config& c) { return format_number(access(const_cast<Config&>(c))); }},
             [key, access](const TextNode& n, Config& c) { access(c) = read_number<T>(n, key); },
             [key, access, lo, hi, range](const Config& c) {
               const T v = access(const_cast<Config&>(c));
               if constexpr (std::is_floating_point_v<T>) {
                 if (!std::isfinite(v)) fail(key, "must be finite (got NaN or infinity)");
               }
               if (!(v >= lo && v <= hi))
                 fail(key, "value " + format_number(v) + " outside " + range);
             }};
}

template <typename E, typename Access>
Row enumeration(std::string key, Access access, std::vector<std::pair<E, std::string>> names,
                const char* tag, const char* desc) {
  std::string choices;
  for (const auto& [value, name] : names) choices += (choices.empty() ? "" : " | ") + name;
  return Row{{key, "enum", choices, tag, desc,
              [access, names](const Config& c) {
                for (const auto& [value, name] : names)
                  if (value == access(const_cast<Config&>(c))) return name;
                return std::string("?");
              }},
             [key, access, names, choices](const TextNode& n, Config& c) {
               if (n.kind != TextNode::Kind::kScalar) fail(key, "expected one of " + choices);
               const std::string& s = n.text;
               for (const auto& [value, name] : names) {
                 if (name == s) {
                   access(c) = value;
                   return;
                 }
               }
               fail(key, "'" + s + "' is not one of " + choices);
             },
             [](const Config&) {}};
}

template <typename Access>
Row boolean(std::string key, Access access, const char* tag, const char* desc) {
  return Row{{key, "bool", "true | false", tag, desc,
              [access](const Config& c) {
                return std::string(access(const_cast<Config&>(c)) ? "true" : "false");
              }},
             [key, access](const TextNode& n, Config& c) {
               const std::string s = is_plain_scalar(n) ? n.text : "";
               const bool yes = s == "true" || s == "True" || s == "TRUE" || s == "1";
               const bool no = s == "false" || s == "False" || s == "FALSE" || s == "0";
               if (!yes && !no) fail(key, "expected true or false");
               access(c) = yes;
             },
             [](const Config&) {}};
}

// A double-quoted YAML (and JSON) string; text values hold no control characters (checked).
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

template <typename Access>
Row text(std::string key, Access access, const char* tag, const char* desc) {
  return Row{{key, "text", "any text", tag, desc,
              [access](const Config& c) { return yaml_quoted(access(const_cast<Config&>(c))); }},
             [key, access](const TextNode& n, Config& c) {
               if (n.kind != TextNode::Kind::kScalar) fail(key, "expected text");
               access(c) = n.text;
             },
             [key, access](const Config& c) {
               const std::string& value = access(const_cast<Config&>(c));
               if (std::any_of(value.begin(), value.end(),
                               [](char ch) { return static_cast<unsigned char>(ch) < 0x20; }))
                 fail(key, "control characters are not allowed");
             }};
}

template <typename Access>
Row int_list(std::string key, Access access, int lo, int hi, const char* tag, const char* desc) {
  const std::string range =
      "1 to 8 integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return Row{{key, "int list", range, tag, desc,
              [access](const Config& c) {
                std::string s = "[";
                for (int v : access(const_cast<Config&>(c)))
                  s += (s.size() > 1 ? ", " : " ") + std::to_string(v);
                return s + " ]";
              }},
             [key, access, range](const TextNode& n, Config& c) {
               if (n.kind != TextNode::Kind::kList) fail(key, "expected a list of " + range);
               std::vector<int> values;
               for (const auto& item : n.items) values.push_back(read_number<int>(item, key));
               access(c) = values;
             },
             [key, access, lo, hi, range](const Config& c) {
               const auto& values = access(const_cast<Config&>(c));
               if (values.empty() || values.size() > 8) fail(key, "expected " + range);
               for (int v : values)
                 if (v < lo || v > hi)
                   fail(key, "value " + std::to_string(v) + " outside " + range);
             }};
}

#define TS_FIELD(expr)      \
  [](Config & c) -> auto& { \
    return c.expr;          \
  }

const std::vector<Row>& rows() {
  static const std::vector<Row> table = [] {
    constexpr const char* kPaper = "paper";
    constexpr const char* kProposed = "proposed";
    constexpr const char* kEngine = "engine";
    std::vector<Row> t;
    t.push_back(enumeration<Model>("model", TS_FIELD(model),
                                   {{Model::kAdaptive, "adaptive"}, {Model::kBase, "base"}}, kPaper,
                                   "adaptive (ECAL 2011) or base (non-adaptive, IROS 2010) model"));
    t.push_back(enumeration<SaliencySource>(
        "saliency", TS_FIELD(saliency),
        {{SaliencySource::kSwarm, "swarm"}, {SaliencySource::kConspicuity, "conspicuity"}}, kEngine,
        "swarm: S = (P^I + P^C)/2; conspicuity: the classical S = (C^I + C^C)/2, no swarm"));
    t.push_back(number<int>("seed", TS_FIELD(seed), 0, 2147483647, kEngine,
                            "seed of the per-p-ant random streams"));
    // frame
    t.push_back(number<int>("frame.processing_width", TS_FIELD(frame.processing_width), 32, 8192,
                            kPaper, "width W0 the input is resized to before processing"));
    t.push_back(number<int>("frame.processing_height", TS_FIELD(frame.processing_height), 32, 8192,
                            kPaper, "height H0 the input is resized to before processing"));
    t.push_back(number<int>("frame.map_width", TS_FIELD(frame.map_width), 16, 4096, kProposed,
                            "width w of the conspicuity, pheromone, saliency and field maps"));
    t.push_back(number<int>("frame.map_height", TS_FIELD(frame.map_height), 12, 4096, kProposed,
                            "height h of the conspicuity, pheromone, saliency and field maps"));
    t.push_back(text("frame.ego_mask", TS_FIELD(frame.ego_mask), kEngine,
                     "the vehicle in view: an 8-bit image, non-zero on the vehicle, scaled to the "
                     "frame; relative to the config file; empty: none"));
    t.push_back(number<float>("frame.ego_bottom", TS_FIELD(frame.ego_bottom), 0.0f, 0.9f, kEngine,
                              "fraction of the frame's rows at the bottom that show the vehicle"));
    t.push_back(number<int>("frame.max_input_pixels", TS_FIELD(frame.max_input_pixels), 1,
                            1'000'000'000, kEngine,
                            "input frames with more pixels than this are rejected, not resized"));
    // conspicuity
    t.push_back(int_list("conspicuity.centre_levels", TS_FIELD(conspicuity.centre_levels), 0, 8,
                         kProposed, "pyramid levels c used as centres (Itti et al. 1998)"));
    t.push_back(int_list("conspicuity.surround_deltas", TS_FIELD(conspicuity.surround_deltas), 1, 6,
                         kProposed, "surround offsets delta; surround level s = c + delta"));
    t.push_back(enumeration<Normalisation>(
        "conspicuity.normalisation", TS_FIELD(conspicuity.normalisation),
        {{Normalisation::kItti, "itti"}, {Normalisation::kMinMax, "minmax"}}, kProposed,
        "N(.): Itti's (1 - mean local maximum)^2 weighting, or plain min-max"));
    t.push_back(enumeration<Opponency>(
        "conspicuity.opponency", TS_FIELD(conspicuity.opponency),
        {{Opponency::kItti, "itti"}, {Opponency::kContrast, "contrast"}}, kProposed,
        "itti: |RG(c) + RG(s)| as Itti et al.; contrast: |RG(c) - RG(s)|, a true centre-surround"));
    t.push_back(number<float>(
        "conspicuity.local_max_threshold", TS_FIELD(conspicuity.local_max_threshold), 0.0f, 1.0f,
        kProposed, "local maxima below this (after scaling to [0,1]) are ignored by N(.)"));
    // swarm
    t.push_back(number<int>("swarm.rounds", TS_FIELD(swarm.rounds), 1, 100000, kProposed,
                            "n: rounds per frame, each creating one p-ant per feature"));
    t.push_back(number<int>("swarm.iterations", TS_FIELD(swarm.iterations), 1, 100000, kProposed,
                            "eta: iterations (steps) per p-ant"));
    t.push_back(number<int>("swarm.batch_size", TS_FIELD(swarm.batch_size), 1, 64, kEngine,
                            "p-ants created from one pheromone state; 1 is the sequential order"));
    t.push_back(number<float>("swarm.lambda", TS_FIELD(swarm.lambda), 0.0f, 1.0f, kProposed,
                              "pheromone maps start each frame at lambda times the warped field"));
    t.push_back(number<float>("swarm.rho0", TS_FIELD(swarm.rho0), 0.0f, 1.0f, kProposed,
                              "creation weight of pheromone vs conspicuity at the first creation"));
    t.push_back(number<float>("swarm.rho_final", TS_FIELD(swarm.rho_final), 0.0f, 1.0f, kProposed,
                              "rho reached at the last creation (grows linearly)"));
    t.push_back(number<float>("swarm.window_width", TS_FIELD(swarm.window_width), 0.0f, 1.0f,
                              kProposed, "creation window width delta_w as a fraction of w"));
    t.push_back(number<float>("swarm.window_height", TS_FIELD(swarm.window_height), 0.0f, 1.0f,
                              kProposed, "creation window height delta_h as a fraction of h"));
    t.push_back(number<float>("swarm.creation_rows", TS_FIELD(swarm.creation_rows), 0.0f, 1.0f,
                              kPaper, "p-ants start within this fraction of h from the bottom"));
    t.push_back(number<int>("swarm.max_rejections", TS_FIELD(swarm.max_rejections), 1, 1000000,
                            kProposed,
                            "rejected creation draws before the last candidate is taken"));
    t.push_back(number<int>("swarm.field_step", TS_FIELD(swarm.field_step), 1, 16, kProposed,
                            "receptive-field step scale, pixels per step"));
    t.push_back(number<float>("swarm.alpha_greedy", TS_FIELD(swarm.alpha_greedy), 0.0f, 100.0f,
                              kProposed, "weight of the greedy behaviour"));
    t.push_back(number<float>("swarm.alpha_track", TS_FIELD(swarm.alpha_track), 0.0f, 100.0f,
                              kProposed, "weight of the track behaviour"));
    t.push_back(number<float>("swarm.alpha_centre", TS_FIELD(swarm.alpha_centre), 0.0f, 100.0f,
                              kProposed, "weight of the centre behaviour"));
    t.push_back(number<float>("swarm.alpha_ahead", TS_FIELD(swarm.alpha_ahead), 0.0f, 100.0f,
                              kProposed, "weight of the ahead behaviour"));
    t.push_back(number<float>("swarm.alpha_commit", TS_FIELD(swarm.alpha_commit), 0.0f, 100.0f,
                              kProposed, "weight of the commit behaviour"));
    t.push_back(number<float>("swarm.alpha_appearance", TS_FIELD(swarm.alpha_appearance), 0.0f,
                              100.0f, kProposed,
                              "weight of the appearance behaviour (towards trail-coloured pixels, "
                              "B(R_a); adaptive model only)"));
    t.push_back(number<float>("swarm.gamma0", TS_FIELD(swarm.gamma0), 0.0f, 100.0f, kProposed,
                              "initial weight gamma of the random fluctuation"));
    t.push_back(number<float>("swarm.gamma_decay", TS_FIELD(swarm.gamma_decay), 0.0f, 1.0f,
                              kProposed, "gamma is multiplied by this after every iteration"));
    t.push_back(number<float>("swarm.centre_threshold", TS_FIELD(swarm.centre_threshold), 0.0f,
                              10.0f, kProposed,
                              "centre: boundary where C drops below this times the path mean"));
    t.push_back(number<int>("swarm.centre_max_scan", TS_FIELD(swarm.centre_max_scan), 1, 1000,
                            kProposed, "centre: longest boundary scan, pixels"));
    t.push_back(number<float>("swarm.epsilon0", TS_FIELD(swarm.epsilon0), 0.0f, 1.0f, kPaper,
                              "base pheromone deposit per visited pixel"));
    t.push_back(number<float>("swarm.beta", TS_FIELD(swarm.beta), 0.0f, 1.0f, kPaper,
                              "adaptive deposit weight of p(T|V) (ignored by the base model)"));
    t.push_back(number<float>("swarm.upsilon", TS_FIELD(swarm.upsilon), 0.0f, 1.0f, kProposed,
                              "fraction of the deposit also laid on the other feature's map"));
    t.push_back(enumeration<CentreBoundary>(
        "swarm.centre_boundary", TS_FIELD(swarm.centre_boundary),
        {{CentreBoundary::kDrop, "drop"},
         {CentreBoundary::kContrast, "contrast"},
         {CentreBoundary::kAppearance, "appearance"}},
        kProposed,
        "centre's boundary: C < threshold c-bar (drop), |C - c-bar| > threshold c-bar (contrast), "
        "or B < threshold b-bar, its path mean (appearance)"));
    t.push_back(enumeration<DepositSpan>(
        "swarm.deposit", TS_FIELD(swarm.deposit),
        {{DepositSpan::kPath, "path"}, {DepositSpan::kHypothesis, "hypothesis"}}, kProposed,
        "path: pheromone on the visited pixels (paper); hypothesis: on each visited pixel's row "
        "span between the centre behaviour's boundaries"));
    // bootstrap
    t.push_back(number<float>("bootstrap.band_initial", TS_FIELD(bootstrap.band_initial), 0.0f,
                              1.0f, kPaper,
                              "creation band width at the first frame, fraction of w"));
    t.push_back(number<float>("bootstrap.band_growth", TS_FIELD(bootstrap.band_growth), 0.0f, 1.0f,
                              kPaper, "creation band growth per frame, fraction of w"));
    // motion
    t.push_back(boolean("motion.enabled", TS_FIELD(motion.enabled), kEngine,
                        "estimate inter-frame motion; false uses the identity"));
    t.push_back(number<float>("motion.scale", TS_FIELD(motion.scale), 0.1f, 1.0f, kProposed,
                              "motion is estimated on the grey frame scaled by this"));
    t.push_back(number<int>("motion.max_corners", TS_FIELD(motion.max_corners), 8, 10000, kProposed,
                            "corners tracked by pyramidal Lucas-Kanade"));
    t.push_back(number<float>("motion.corner_quality", TS_FIELD(motion.corner_quality), 1e-4f, 1.0f,
                              kProposed, "minimum corner quality (Shi-Tomasi), relative"));
    t.push_back(number<float>("motion.corner_min_distance", TS_FIELD(motion.corner_min_distance),
                              1.0f, 100.0f, kProposed, "minimum distance between corners, pixels"));
    t.push_back(number<int>("motion.min_inliers", TS_FIELD(motion.min_inliers), 4, 10000, kProposed,
                            "fewer RANSAC inliers than this is a motion failure"));
    t.push_back(number<float>("motion.ransac_threshold", TS_FIELD(motion.ransac_threshold), 0.1f,
                              50.0f, kProposed, "RANSAC reprojection threshold, pixels"));
    // field
    t.push_back(number<float>("field.sigma_excitation", TS_FIELD(field.sigma_excitation), 1e-3f,
                              1.0f, kProposed, "excitation Gaussian sigma, fraction of w"));
    t.push_back(number<float>("field.gain_excitation", TS_FIELD(field.gain_excitation), 0.0f,
                              100.0f, kProposed, "excitation gain k_e"));
    t.push_back(number<float>("field.sigma_inhibition", TS_FIELD(field.sigma_inhibition), 1e-3f,
                              1.0f, kProposed, "inhibition Gaussian sigma, fraction of w"));
    t.push_back(number<float>("field.gain_inhibition", TS_FIELD(field.gain_inhibition), 0.0f,
                              100.0f, kProposed, "inhibition gain k_i"));
    t.push_back(number<float>("field.coupling", TS_FIELD(field.coupling), 0.0f, 100.0f, kProposed,
                              "k: overall gain of the lateral interaction"));
    t.push_back(number<float>("field.input_gain", TS_FIELD(field.input_gain), 0.0f, 100.0f,
                              kProposed, "g: gain of the saliency input"));
    t.push_back(enumeration<FieldInput>(
        "field.input", TS_FIELD(field.input),
        {{FieldInput::kRaw, "raw"}, {FieldInput::kMaxNormalised, "max-normalised"}}, kProposed,
        "raw: the field is driven by g S; max-normalised: by g S / max(S) (0 on featureless "
        "frames)"));
    t.push_back(enumeration<FieldEvidence>(
        "field.evidence", TS_FIELD(field.evidence),
        {{FieldEvidence::kNone, "none"}, {FieldEvidence::kAppearance, "appearance"}}, kProposed,
        "max-normalised input scaled by nothing, or by the frame's trail evidence: the contrast of "
        "B on the pixels the p-ants marked against the whole frame (adaptive model)"));
    t.push_back(number<float>("field.evidence_floor", TS_FIELD(field.evidence_floor), 0.0f, 1.0f,
                              kProposed, "evidence at and below which the field gets no input"));
    t.push_back(number<float>("field.evidence_full", TS_FIELD(field.evidence_full), 0.0f, 1.0f,
                              kProposed, "evidence from which the field gets its whole input"));
    t.push_back(number<float>("field.input_blur", TS_FIELD(field.input_blur), 0.0f, 0.5f, kProposed,
                              "sigma of a Gaussian blur of S before it drives the field, fraction "
                              "of w (0: none)"));
    t.push_back(number<float>("field.resting_level", TS_FIELD(field.resting_level), -10.0f, 10.0f,
                              kProposed, "h_rest: resting potential"));
    t.push_back(number<float>("field.dt_over_tau", TS_FIELD(field.dt_over_tau), 1e-4f, 1.0f,
                              kProposed, "Euler step dt / tau"));
    t.push_back(number<int>("field.steps", TS_FIELD(field.steps), 1, 1000, kProposed,
                            "Euler steps K per frame"));
    // appearance
    t.push_back(number<float>("appearance.kappa", TS_FIELD(appearance.kappa), 0.0f, 1.0f, kPaper,
                              "reference histogram rate Theta = kappa * max(F)"));
    t.push_back(enumeration<ReferenceUpdate>(
        "appearance.update", TS_FIELD(appearance.update),
        {{ReferenceUpdate::kText, "text"}, {ReferenceUpdate::kPrinted, "printed"}}, kProposed,
        "text: h_ref <- (1-Theta) h_ref + Theta h; printed: Eq. 5 as printed"));
    t.push_back(number<float>("appearance.gate_width", TS_FIELD(appearance.gate_width), 0.0f, 1.0f,
                              kPaper,
                              "learn only when the blob centroid is within this * w of centre"));
    t.push_back(number<float>("appearance.gate_confidence", TS_FIELD(appearance.gate_confidence),
                              0.0f, 1.0f, kProposed,
                              "learn only at this trail evidence or above (the confidence; 1 "
                              "before the first learning)"));
    t.push_back(number<float>(
        "appearance.gate_overlap", TS_FIELD(appearance.gate_overlap), 0.0f, 1.0f, kProposed,
        "learn only when this share of the blob lies in the previous frame's blob, warped"));
    t.push_back(number<float>("appearance.gate_clearance", TS_FIELD(appearance.gate_clearance),
                              0.0f, 1000.0f, kProposed,
                              "learn only when the blob is this far from the ego vehicle, map px"));
    t.push_back(enumeration<Backprojection>(
        "appearance.backprojection", TS_FIELD(appearance.backprojection),
        {{Backprojection::kReference, "reference"}, {Backprojection::kRatio, "ratio"}}, kProposed,
        "reference: B = h_ref / max h_ref, h_ref from the blob (paper); ratio: B = h_T / (h_T + "
        "h_B), h_T from the trail region's core and h_B from outside the region"));
    t.push_back(number<int>("appearance.margin", TS_FIELD(appearance.margin), 0, 100, kProposed,
                            "ratio: the region is eroded by this (trail) and dilated by this "
                            "(background), map pixels"));
    // output
    t.push_back(number<float>("output.threshold", TS_FIELD(output.threshold), 0.0f, 1.0f, kPaper,
                              "trail blob: field activity above this"));
    t.push_back(enumeration<BlobThreshold>(
        "output.threshold_mode", TS_FIELD(output.threshold_mode),
        {{BlobThreshold::kAbsolute, "absolute"}, {BlobThreshold::kRelative, "relative"}}, kPaper,
        "absolute: F > threshold; relative: F > threshold * max(F) (Fig. 4 caption)"));
    t.push_back(enumeration<RegionSource>(
        "output.region", TS_FIELD(output.region),
        {{RegionSource::kField, "field"}, {RegionSource::kAppearance, "appearance"}}, kProposed,
        "trail region: the blob grown through F above region_threshold (field), or through the "
        "back-projection B above it (appearance; the base model, without B, grows through F)"));
    t.push_back(number<float>("output.region_threshold", TS_FIELD(output.region_threshold), 0.0f,
                              1.0f, kProposed,
                              "trail region: F (or B) above this, connected to the blob"));
    t.push_back(enumeration<OutputMasks>(
        "output.masks", TS_FIELD(output.masks),
        {{OutputMasks::kInput, "input"}, {OutputMasks::kMap, "map"}, {OutputMasks::kNone, "none"}},
        kEngine,
        "the masks a result holds: input: the blob's and the region's at map and input size; "
        "map: at map size only (mask_input, region_input empty); none: none. Every other output "
        "is the same"));
    // trail
    t.push_back(boolean("trail.enabled", TS_FIELD(trail.enabled), kEngine,
                        "the trail model: region, heading, presence and the creation band from "
                        "a tracked shape (false: the region grown from the blob)"));
    t.push_back(number<float>("trail.cue_weight", TS_FIELD(trail.cue_weight), 0.0f, 10.0f, kEngine,
                              "weight of the cues' summed log-likelihood ratios in E"));
    t.push_back(number<float>("trail.pheromone_weight", TS_FIELD(trail.pheromone_weight), 0.0f,
                              100.0f, kEngine, "weight of S / max S in the evidence E"));
    t.push_back(number<float>("trail.field_weight", TS_FIELD(trail.field_weight), 0.0f, 100.0f,
                              kEngine,
                              "weight of the previous field moved with the camera, F~, in E"));
    t.push_back(number<float>("trail.bias", TS_FIELD(trail.bias), -10.0f, 10.0f, kEngine,
                              "constant added to E: the log prior ratio of a trail pixel"));
    t.push_back(number<float>("trail.learning_rate", TS_FIELD(trail.learning_rate), 0.0f, 1.0f,
                              kEngine, "rate of the trail and background histograms per frame"));
    t.push_back(number<int>("trail.learning_margin", TS_FIELD(trail.learning_margin), 0, 100,
                            kEngine, "background pixels lie beyond this from the region, map px"));
    t.push_back(number<int>("trail.tracked", TS_FIELD(trail.tracked), 1, 64, kEngine,
                            "shapes kept and refined from frame to frame"));
    t.push_back(boolean("trail.tracking", TS_FIELD(trail.tracking), kEngine,
                        "the previous frame's shapes, moved with the camera, seed the search"));
    t.push_back(enumeration<TrailColdStart>(
        "trail.cold_start", TS_FIELD(trail.cold_start),
        {{TrailColdStart::kLayout, "layout"}, {TrailColdStart::kPheromone, "pheromone"}}, kEngine,
        "first appearance before one is learned: the bottom centre against what lies away from it "
        "(layout), or the pixels the p-ants marked against the others (pheromone)"));
    t.push_back(boolean("trail.cold_start_sides", TS_FIELD(trail.cold_start_sides), kEngine,
                        "layout cold start: while the centre's fit finds no trail, also sample it "
                        "towards either side (0.25 w, 0.75 w), for a camera turned away from it "
                        "(docs/model.md, section 10)"));
    t.push_back(number<float>(
        "trail.cold_start_narrow", TS_FIELD(trail.cold_start_narrow), 0.0f, 0.25f, kEngine,
        "layout cold start: while the first sample's fit finds no trail, also fit a centre "
        "sample of this half-width at the bottom (a share of the width; the first's is 0.25), "
        "for a narrow trail (0: none)"));
    t.push_back(number<float>("trail.side_margin", TS_FIELD(trail.side_margin), 0.0f, 100.0f,
                              kEngine,
                              "with trail.cold_start_sides: a side's fit is kept when its presence "
                              "log-odds beat the centre's by this margin"));
    t.push_back(number<int>("trail.refine_passes", TS_FIELD(trail.refine_passes), 0, 10, kEngine,
                            "pattern-search passes per kept shape, each halving the steps"));
    t.push_back(number<int>("trail.edge_radius", TS_FIELD(trail.edge_radius), 0, 100, kEngine,
                            "row-by-row edge refinement: largest offset from the shape, map px"));
    t.push_back(number<float>("trail.edge_step_cost", TS_FIELD(trail.edge_step_cost), 0.0f, 100.0f,
                              kEngine,
                              "edge refinement: cost of a pixel of offset change per row"));
    t.push_back(number<float>("trail.edge_offset_cost", TS_FIELD(trail.edge_offset_cost), 0.0f,
                              100.0f, kEngine, "edge refinement: cost per pixel of offset"));
    t.push_back(boolean("trail.median", TS_FIELD(trail.median), kEngine,
                        "cut a two-track trail's grass median out of the region"));
    t.push_back(number<float>("trail.median_contrast", TS_FIELD(trail.median_contrast), 0.0f,
                              100.0f, kEngine,
                              "a median is cut out when its mean evidence is below minus this"));
    t.push_back(number<float>("trail.creation_share", TS_FIELD(trail.creation_share), 0.0f, 1.0f,
                              kEngine,
                              "p-ants start on this middle share of the trail's bottom span "
                              "(0: the bootstrap band)"));
    t.push_back(number<float>("trail.field_outside", TS_FIELD(trail.field_outside), 0.0f, 1.0f,
                              kEngine,
                              "weight of S outside the trail region in the field's input"));
    t.push_back(number<float>("trail.presence_bias", TS_FIELD(trail.presence_bias), -100.0f, 100.0f,
                              kEngine, "presence: the per-frame log-odds' constant"));
    t.push_back(number<float>("trail.presence_contrast", TS_FIELD(trail.presence_contrast), -100.0f,
                              100.0f, kEngine,
                              "presence: weight of E's contrast between interior and flanks"));
    t.push_back(number<float>(
        "trail.presence_texture", TS_FIELD(trail.presence_texture), -100.0f, 100.0f, kEngine,
        "presence: weight of the flanks' texture level minus the interior's"));
    t.push_back(number<float>("trail.presence_pheromone", TS_FIELD(trail.presence_pheromone),
                              -100.0f, 100.0f, kEngine,
                              "presence: weight of the share of S inside the shape"));
    t.push_back(number<float>("trail.presence_overlap", TS_FIELD(trail.presence_overlap), -100.0f,
                              100.0f, kEngine,
                              "presence: weight of the overlap with the previous shape, warped"));
    t.push_back(number<float>("trail.presence_bottom", TS_FIELD(trail.presence_bottom), -100.0f,
                              100.0f, kEngine,
                              "presence: weight of the share of the bottom row the shape covers"));
    t.push_back(number<float>("trail.presence_agreement", TS_FIELD(trail.presence_agreement),
                              -100.0f, 100.0f, kEngine,
                              "presence: weight of the interior colours' agreement with the "
                              "learned trail colours (Bhattacharyya)"));
    t.push_back(number<float>("trail.presence_interior", TS_FIELD(trail.presence_interior), -100.0f,
                              100.0f, kEngine, "presence: weight of the interior's mean evidence"));
    t.push_back(number<float>("trail.presence_learned", TS_FIELD(trail.presence_learned), -100.0f,
                              100.0f, kEngine,
                              "presence: added once the trail's appearance has been learned"));
    t.push_back(number<float>("trail.presence_similarity", TS_FIELD(trail.presence_similarity),
                              -100.0f, 100.0f, kEngine,
                              "presence: weight of the interior's colour similarity to its flanks "
                              "(Bhattacharyya)"));
    t.push_back(number<float>("trail.presence_vegetation", TS_FIELD(trail.presence_vegetation),
                              -100.0f, 100.0f, kEngine,
                              "presence: weight of the interior's share of green vegetation "
                              "colours"));
    t.push_back(number<float>("trail.presence_greener_flanks",
                              TS_FIELD(trail.presence_greener_flanks), -100.0f, 100.0f, kEngine,
                              "presence: weight of the flanks' share of green vegetation colours "
                              "less the interior's"));
    t.push_back(number<float>("trail.presence_memory", TS_FIELD(trail.presence_memory), 0.0f, 1.0f,
                              kEngine,
                              "presence: share of the log-odds carried to the next frame"));
    t.push_back(number<float>("trail.presence_threshold", TS_FIELD(trail.presence_threshold), 0.0f,
                              1.0f, kEngine, "the trail is present at this probability or above"));
    t.push_back(number<float>("trail.answer_bias", TS_FIELD(trail.answer_bias), -100.0f, 100.0f,
                              kEngine,
                              "confidence: the constant of the log-odds that the blob lies on "
                              "the trail when one is in view"));
    t.push_back(number<float>("trail.answer_contrast", TS_FIELD(trail.answer_contrast), -100.0f,
                              100.0f, kEngine,
                              "confidence: weight of E's contrast between interior and flanks"));
    t.push_back(number<float>("trail.answer_pheromone", TS_FIELD(trail.answer_pheromone), -100.0f,
                              100.0f, kEngine,
                              "confidence: weight of the share of S inside the shape"));
    t.push_back(number<float>(
        "trail.answer_bottom", TS_FIELD(trail.answer_bottom), -100.0f, 100.0f, kEngine,
        "confidence: weight of the share of the bottom row the shape covers"));
    t.push_back(number<float>("trail.answer_similarity", TS_FIELD(trail.answer_similarity), -100.0f,
                              100.0f, kEngine,
                              "confidence: weight of the interior's colour similarity to its "
                              "flanks (Bhattacharyya)"));
    t.push_back(number<float>("trail.answer_vegetation", TS_FIELD(trail.answer_vegetation), -100.0f,
                              100.0f, kEngine,
                              "confidence: weight of the interior's share of green vegetation "
                              "colours"));
    t.push_back(number<int>("trail.confirm_frames", TS_FIELD(trail.confirm_frames), 1, 1000,
                            kEngine,
                            "the first appearance is learned once a trail has been present this "
                            "many frames in a row"));
    t.push_back(number<float>("trail.confirm_presence", TS_FIELD(trail.confirm_presence), 0.0f,
                              1.0f, kEngine,
                              "the presence probability a present frame needs to count towards "
                              "trail.confirm_frames (0: any present frame counts)"));
    t.push_back(number<int>("trail.forget_after", TS_FIELD(trail.forget_after), 1, 1000000, kEngine,
                            "the learned appearance is forgotten after this many frames in a row "
                            "without a trail"));
    t.push_back(number<float>("trail.research_presence", TS_FIELD(trail.research_presence), 0.0f,
                              1.0f, kEngine,
                              "a frame the learned appearance finds no trail on is fitted from its "
                              "own appearance too; a trail present there at this probability "
                              "replaces the learned one, which is forgotten (0: never)"));
    return t;
  }();
  return table;
}

#undef TS_FIELD

const Row* find_row(const std::string& key) {
  for (const auto& row : rows())
    if (row.info.key == key) return &row;
  return nullptr;
}

std::string known_sections() {
  std::set<std::string> sections;
  for (const auto& row : rows()) sections.insert(row.info.key.substr(0, row.info.key.find('.')));
  std::string s;
  for (const auto& name : sections) s += (s.empty() ? "" : ", ") + name;
  return s;
}

// Keys are applied in file order, so a key given twice takes its later value.
void read_node(const TextNode& node, const std::string& key, Config& config) {
  if (const Row* row = find_row(key)) {
    try {
      row->read(node, config);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (line " + std::to_string(node.line) + ")");
    }
    return;
  }
  bool section = false;
  for (const auto& row : rows()) section |= row.info.key.rfind(key + ".", 0) == 0;
  if (section && node.kind == TextNode::Kind::kMap) {
    for (const auto& [name, child] : node.entries) read_node(child, key + "." + name, config);
    return;
  }
  if (section)
    fail(key, "is a section: expected its keys indented beneath it (line " +
                  std::to_string(node.line) + ")");
  fail(key, "unknown key (sections: " + known_sections() + ")");
}

}  // namespace

const std::vector<ParamInfo>& parameter_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& row : rows()) v.push_back(row.info);
    return v;
  }();
  return infos;
}

void Config::validate() const {
  for (const auto& row : rows()) row.check(*this);
  if (frame.map_width > frame.processing_width || frame.map_height > frame.processing_height)
    throw ConfigError("config keys 'frame.map_width'/'frame.map_height': the map (" +
                      std::to_string(frame.map_width) + "x" + std::to_string(frame.map_height) +
                      ") must not be larger than the processing frame (" +
                      std::to_string(frame.processing_width) + "x" +
                      std::to_string(frame.processing_height) + ")");
  int deepest = 0;
  for (int c : conspicuity.centre_levels)
    for (int d : conspicuity.surround_deltas) deepest = std::max(deepest, c + d);
  const int smallest = std::min(frame.processing_width, frame.processing_height);
  if ((smallest >> deepest) < 1)
    throw ConfigError(
        "config keys 'conspicuity.centre_levels'/'conspicuity.surround_deltas': "
        "deepest surround level " +
        std::to_string(deepest) + " is smaller than one pixel for a " + std::to_string(smallest) +
        "-pixel processing frame");
}

Config Config::parse(const std::string& text, const std::string& format) {
  if (format != "yaml" && format != "json")
    throw ConfigError("config: unknown format '" + format + "' (expected yaml or json)");
  const TextNode root = format == "json" ? parse_json_text(text) : parse_yaml_text(text);
  if (root.kind != TextNode::Kind::kMap)
    throw ConfigError("config: malformed yaml, line " + std::to_string(root.line) +
                      ": expected 'key: value' lines at the top level, not a list");
  Config config;
  for (const auto& [name, child] : root.entries) read_node(child, name, config);
  config.validate();
  return config;
}

Config Config::load(const std::string& path) {
  std::string format;
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "yaml" || ext == "yml")
    format = "yaml";
  else if (ext == "json")
    format = "json";
  else
    throw ConfigError("config file '" + path + "': expected a .yaml, .yml or .json file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("config file '" + path + "': cannot be opened");
  std::stringstream buffer;
  buffer << in.rdbuf();
  Config config;
  try {
    config = parse(buffer.str(), format);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  // Paths in a config file are relative to the file.
  const std::filesystem::path mask = config.frame.ego_mask;
  if (!mask.empty() && mask.is_relative())
    config.frame.ego_mask = (std::filesystem::path(path).parent_path() / mask).lexically_normal();
  return config;
}

std::string Config::dump() const {
  std::ostringstream out;
  out << "%YAML:1.0\n---\n"
         "# trailswarm configuration. Every key is optional; absent keys keep these defaults.\n"
         "# Tags: [paper] fixed by Santana et al. (ECAL 2011); [proposed] unpublished default;\n"
         "# [engine] implementation choice. Ranges are inclusive.\n";
  std::string section;
  for (const auto& info : parameter_table()) {
    const auto dot = info.key.find('.');
    const std::string sec = dot == std::string::npos ? "" : info.key.substr(0, dot);
    const std::string name = dot == std::string::npos ? info.key : info.key.substr(dot + 1);
    if (sec != section) {
      out << "\n" << sec << ":\n";
      section = sec;
    }
    const std::string indent = sec.empty() ? "" : "  ";
    out << indent << "# [" << info.tag << "] " << info.description << "; " << info.range << "\n"
        << indent << name << ": " << info.get(*this) << "\n";
  }
  return out.str();
}

}  // namespace trailswarm
