#include "tools/eval/dataset.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ego_mask.hpp"

namespace trailswarm::eval {
namespace fs = std::filesystem;
namespace {

cv::Mat read_image(const fs::path& file, int flags) {
  cv::Mat image = cv::imread(file.string(), flags);
  if (image.empty()) throw DatasetError("cannot read image '" + file.string() + "'");
  return image;
}

// A still, its trail mask and its camera mount, checked to be of one size.
struct Still {
  cv::Mat image, trail;
  Mount mount = Mount::kLow;
};

Still read_ycor_still(const fs::path& folder) {
  const cv::Mat labels = read_image(folder / "labels.png", cv::IMREAD_COLOR);
  Still still{read_image(folder / "rgb.jpg", cv::IMREAD_COLOR), ycor_trail_mask(labels),
              ycor_mount(ycor_void_mask(labels))};
  if (still.image.size() != still.trail.size())
    throw DatasetError("'" + folder.string() + "': rgb.jpg and labels.png differ in size");
  return still;
}

bool is_iid_folder(const fs::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  return entry.is_directory() && name.size() > 3 && name.rfind("iid", 0) == 0 &&
         std::all_of(name.begin() + 3, name.end(), ::isdigit);
}

// iid -> folder, from <dir> itself or its split subfolders.
std::map<int, fs::path> ycor_stills(const fs::path& dir) {
  std::map<int, fs::path> stills;
  auto scan = [&](const fs::path& folder) {
    for (const auto& entry : fs::directory_iterator(folder))
      if (is_iid_folder(entry))
        stills[std::stoi(entry.path().filename().string().substr(3))] = entry.path();
  };
  scan(dir);
  if (stills.empty())
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_directory()) scan(entry.path());
  if (stills.empty()) throw DatasetError("no YCOR iidNNNNNN folders in '" + dir.string() + "'");
  return stills;
}

// The vehicle of the sequence's frames seen from the given file (scaled to the frame size).
void attach_ego_mask(Sequence& sequence, const fs::path& file) {
  Config config;
  config.frame.ego_mask = file.string();
  const cv::Size size = sequence.frames.front().size();
  sequence.ego_mask = EgoMask(config, size, size).processing().clone();
  sequence.ego_mask_file = file.string();
}

std::vector<SequenceSpec> ycor_runs(const fs::path& dir, const std::map<int, fs::path>& stills,
                                    const EgoMasks& masks) {
  fs::path csv = dir / "runs.csv";
  if (!fs::exists(csv)) csv = dir.parent_path() / "runs.csv";
  std::ifstream in(csv);
  if (!in)
    throw DatasetError("protocol runs needs runs.csv in '" + dir.string() + "' or its parent");
  std::vector<SequenceSpec> specs;
  std::string line;
  std::getline(in, line);  // header: run,split,first_iid,last_iid,n_images
  while (std::getline(in, line)) {
    int run = 0, first = 0, last = 0;
    char split[64];
    if (std::sscanf(line.c_str(), "%d,%63[^,],%d,%d", &run, split, &first, &last) != 4)
      throw DatasetError(csv.string() + ": malformed line '" + line + "'");
    std::vector<fs::path> folders;
    for (int iid = first; iid <= last; ++iid) {
      const auto it = stills.find(iid);
      if (it == stills.end())
        throw DatasetError(csv.string() + ": run " + std::to_string(run) + " needs iid " +
                           std::to_string(iid) + ", which is not in '" + dir.string() + "'");
      folders.push_back(it->second);
    }
    char name[32];
    std::snprintf(name, sizeof name, "run%03d", run);
    specs.push_back(
        {name, run, [folders, masks] {
           Sequence sequence;
           int hood = 0;  // the run's mount: its stills' majority
           for (const fs::path& folder : folders) {
             Still still = read_ycor_still(folder);
             sequence.frames.push_back(still.image);
             sequence.trails.push_back(still.trail);
             hood += still.mount == Mount::kHood;
           }
           const fs::path& mask = masks.files[static_cast<int>(
               2 * hood >= static_cast<int>(folders.size()) ? Mount::kHood : Mount::kLow)];
           if (!mask.empty()) attach_ego_mask(sequence, mask);
           return sequence;
         }});
  }
  return specs;
}

// The stills' trail fractions (smooth + rough) from class_fractions.csv in dir or its parent.
std::map<int, double> ycor_trail_fractions(const fs::path& dir) {
  fs::path csv = dir / "class_fractions.csv";
  if (!fs::exists(csv)) csv = dir.parent_path() / "class_fractions.csv";
  std::ifstream in(csv);
  if (!in)
    throw DatasetError("protocols no-trail and cut need class_fractions.csv in '" + dir.string() +
                       "' or its parent");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw DatasetError(csv.string() + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t iid = column("iid"), smooth = column("smooth_trail"),
                    rough = column("rough_trail");
  std::map<int, double> fractions;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    try {
      fractions[std::stoi(cells.at(iid).substr(3))] =
          std::stod(cells.at(smooth)) + std::stod(cells.at(rough));
    } catch (const std::exception&) {
      throw DatasetError(csv.string() + ": malformed line '" + line + "'");
    }
  }
  return fractions;
}

constexpr double kNoTrailFraction = 0.001;  // a still "without a trail": under 0.1%

// Appends frames [first, first + count) of the still's sway to the sequence, as one view.
void append_sway(const Still& still, const SwayOptions& sway, std::uint64_t key, int first,
                 int count, Sequence& sequence) {
  SwayOptions options = sway;
  options.frames = first + count;
  const SwayCamera camera = sway_camera(still.image.size(), options, key);
  const cv::Matx33d to_unit(1.0 / still.image.cols, 0, 0, 0, 1.0 / still.image.rows, 0, 0, 0, 1);
  for (int t = first; t < first + count; ++t) {
    sequence.frames.emplace_back();
    cv::Mat trail;
    sway_frame(camera, t, still.image, still.trail, sway.size, sequence.frames.back(), trail);
    if (!still.trail.empty()) sequence.trails.push_back(trail);
    sequence.view_frame.push_back(t - first);
    sequence.to_still.push_back(to_unit * camera.homography(t).inv());
  }
}

// A folder removed with everything in it when this goes (errors ignored: it is temporary).
struct RemovedFolder {
  explicit RemovedFolder(fs::path folder) : path(std::move(folder)) {}
  RemovedFolder(const RemovedFolder&) = delete;
  RemovedFolder& operator=(const RemovedFolder&) = delete;
  ~RemovedFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

std::vector<SequenceSpec> open_ycor(const fs::path& dir, const ProtocolOptions& options) {
  const std::map<int, fs::path> stills = ycor_stills(dir);
  EgoMasks masks;
  if (options.ego_mask == "auto") {
    const bool temporary = options.ego_mask_dir.empty();
    // (One folder per call: another call's sequences may outlive these.)
    static std::atomic<int> calls{0};
    const fs::path folder = temporary ? fs::temp_directory_path() /
                                            ("trailswarm-ego-masks-" + std::to_string(getpid()) +
                                             "-" + std::to_string(calls++))
                                      : options.ego_mask_dir;
    // (Owned before the masks are written, so that a failure removes it too.)
    std::shared_ptr<const void> owner;
    if (temporary) owner = std::make_shared<const RemovedFolder>(folder);
    masks = build_ycor_ego_masks(dir, folder);
    masks.temporary_folder = owner;
  }
  if (options.protocol == Protocol::kRuns) return ycor_runs(dir, stills, masks);
  std::map<int, double> fractions;
  std::vector<int> without_trail;
  if (options.protocol == Protocol::kNoTrail || options.protocol == Protocol::kCut) {
    fractions = ycor_trail_fractions(dir);
    for (const auto& [iid, folder] : stills)
      if (fractions.count(iid) && fractions[iid] < kNoTrailFraction) without_trail.push_back(iid);
    if (without_trail.empty())
      throw DatasetError("no still in '" + dir.string() + "' has under 0.1% trail");
  }
  std::vector<SequenceSpec> specs;
  const SwayOptions sway = options.sway;
  const Protocol protocol = options.protocol;
  for (const auto& [iid, folder] : stills) {
    const bool trail = !fractions.count(iid) || fractions[iid] >= kNoTrailFraction;
    if ((protocol == Protocol::kNoTrail && trail) || (protocol == Protocol::kCut && !trail))
      continue;
    fs::path cut_to;
    if (protocol == Protocol::kCut)
      cut_to = stills.at(without_trail[static_cast<std::size_t>(iid) % without_trail.size()]);
    specs.push_back({folder.filename().string(), iid, [folder, cut_to, sway, protocol, iid, masks] {
                       const Still still = read_ycor_still(folder);
                       Sequence sequence;
                       const auto key = static_cast<std::uint64_t>(iid);
                       if (protocol == Protocol::kStatic) {  // the image, shared by every frame
                         sequence.frames.assign(sway.frames, still.image);
                         sequence.trails.assign(sway.frames, still.trail);
                         const fs::path& mask = masks.files[static_cast<int>(still.mount)];
                         if (!mask.empty()) attach_ego_mask(sequence, mask);
                         return sequence;
                       }
                       append_sway(still, sway, key, 0, sway.frames, sequence);
                       if (protocol == Protocol::kCut) {
                         const Still other = read_ycor_still(cut_to);
                         append_sway(other, sway, key, 0, sway.frames, sequence);
                         append_sway(still, sway, key, sway.frames, sway.frames, sequence);
                       }
                       return sequence;
                     }});
  }
  return specs;
}

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

Sequence read_seq_folder(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder / "frames"))
    if (entry.is_regular_file() && is_image_file(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DatasetError("'" + (folder / "frames").string() + "' holds no images");
  Sequence sequence;
  for (const fs::path& file : files) {
    fs::path mask = folder / "masks" / file.filename();
    if (!fs::exists(mask)) mask = (folder / "masks" / file.stem()).string() + ".png";
    if (!fs::exists(mask)) throw DatasetError("no mask for frame '" + file.string() + "'");
    sequence.frames.push_back(read_image(file, cv::IMREAD_COLOR));
    const cv::Mat labels = read_image(mask, cv::IMREAD_GRAYSCALE);
    if (labels.size() != sequence.frames.back().size())
      throw DatasetError("mask '" + mask.string() + "' differs in size from its frame");
    sequence.trails.push_back(labels > 0);
  }
  return sequence;
}

std::vector<SequenceSpec> open_seq(const fs::path& dir, const ProtocolOptions& options) {
  if (options.protocol != Protocol::kRuns)
    throw std::invalid_argument(std::string("protocol ") + protocol_name(options.protocol) +
                                " needs stills (ycor:); seq: sequences are evaluated as they "
                                "are (--protocol runs)");
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory() && fs::is_directory(entry.path() / "frames") &&
        fs::is_directory(entry.path() / "masks"))
      folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  if (folders.empty())
    throw DatasetError("no sequence folders (with frames/ and masks/) in '" + dir.string() + "'");
  std::vector<SequenceSpec> specs;
  for (std::size_t i = 0; i < folders.size(); ++i)
    specs.push_back({folders[i].filename().string(), static_cast<int>(i),
                     [folder = folders[i]] { return read_seq_folder(folder); }});
  return specs;
}

// The stills of DERIVED_labels.csv (side.hpp), each seen from a cold start: the still repeated
// (static) or seen by the swaying camera (sway).
std::vector<SequenceSpec> open_redtail(const fs::path& dir, const ProtocolOptions& options) {
  if (options.protocol != Protocol::kStatic && options.protocol != Protocol::kSway)
    throw std::invalid_argument(std::string("protocol ") + protocol_name(options.protocol) +
                                " needs trail masks; redtail: stills are seen by the static or "
                                "the sway protocol");
  std::vector<SequenceSpec> specs;
  const std::vector<SideLabel> labels = read_side_labels(dir / "DERIVED_labels.csv");
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const fs::path file = dir / labels[i].file;
    if (!fs::is_regular_file(file))
      throw DatasetError("'" + file.string() + "', labelled in DERIVED_labels.csv, does not exist");
    specs.push_back({file.stem().string(), static_cast<int>(i),
                     [file, options, key = static_cast<std::uint64_t>(i), side = labels[i].side] {
                       Still still;
                       still.image = read_image(file, cv::IMREAD_COLOR);
                       Sequence sequence;
                       if (options.protocol == Protocol::kStatic)
                         sequence.frames.assign(options.sway.frames, still.image);
                       else
                         append_sway(still, options.sway, key, 0, options.sway.frames, sequence);
                       sequence.side = side;
                       return sequence;
                     }});
  }
  return specs;
}

int parse_count(const std::string& text, const std::string& term, int lo) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < lo)
    throw std::invalid_argument("selector term '" + term + "': expected an integer >= " +
                                std::to_string(lo) + ", got '" + text + "'");
  return value;
}

}  // namespace

Protocol parse_protocol(const std::string& name) {
  for (Protocol p :
       {Protocol::kSway, Protocol::kStatic, Protocol::kRuns, Protocol::kNoTrail, Protocol::kCut})
    if (name == protocol_name(p)) return p;
  throw std::invalid_argument("unknown protocol '" + name +
                              "' (sway, static, runs, no-trail or cut)");
}

std::vector<Protocol> parse_protocols(const std::string& list) {
  std::vector<Protocol> protocols;
  std::stringstream names(list);
  for (std::string name; std::getline(names, name, ',');) {
    const Protocol protocol = parse_protocol(name);
    if (std::find(protocols.begin(), protocols.end(), protocol) != protocols.end())
      throw std::invalid_argument("protocol '" + name + "' listed twice");
    protocols.push_back(protocol);
  }
  if (protocols.empty() || list.back() == ',')
    throw std::invalid_argument("an empty protocol name in '" + list + "'");
  return protocols;
}

const char* protocol_name(Protocol protocol) {
  switch (protocol) {
    case Protocol::kSway:
      return "sway";
    case Protocol::kStatic:
      return "static";
    case Protocol::kRuns:
      return "runs";
    case Protocol::kNoTrail:
      return "no-trail";
    case Protocol::kCut:
      return "cut";
  }
  return "?";
}

std::vector<SequenceSpec> open_dataset(const std::string& dataset, const ProtocolOptions& options) {
  const auto colon = dataset.find(':');
  const std::string kind = dataset.substr(0, colon);
  if (colon == std::string::npos || (kind != "ycor" && kind != "seq" && kind != "redtail"))
    throw std::invalid_argument("dataset '" + dataset +
                                "': expected ycor:<dir>, seq:<dir> or redtail:<dir>");
  const fs::path dir = dataset.substr(colon + 1);
  if (!fs::is_directory(dir))
    throw DatasetError("dataset folder '" + dir.string() + "' does not exist");
  if (options.ego_mask == "auto" && kind != "ycor")
    throw std::invalid_argument("--ego-mask auto needs YCOR's void labels (ycor:<dir>)");
  if (!options.ego_mask.empty() && options.protocol != Protocol::kStatic &&
      options.protocol != Protocol::kRuns)
    throw std::invalid_argument(
        std::string("--ego-mask serves the static and runs protocols; the ") +
        protocol_name(options.protocol) +
        " protocol's virtual camera moves the vehicle in the frame");
  std::vector<SequenceSpec> specs = kind == "ycor"  ? open_ycor(dir, options)
                                    : kind == "seq" ? open_seq(dir, options)
                                                    : open_redtail(dir, options);
  if (options.ego_mask.empty() || options.ego_mask == "auto") return specs;
  try {  // one file for every sequence: refused now, not in the middle of the run
    Config config;
    config.frame.ego_mask = options.ego_mask;
    EgoMask(config, {64, 48}, {64, 48});
  } catch (const ConfigError& e) {
    throw std::invalid_argument(std::string("--ego-mask: ") + e.what());
  }
  for (SequenceSpec& spec : specs)
    spec.load = [load = std::move(spec.load), file = fs::path(options.ego_mask)] {
      Sequence sequence = load();
      attach_ego_mask(sequence, file);
      return sequence;
    };
  return specs;
}

const char* mount_name(Mount mount) {
  return mount == Mount::kHood ? "hood" : "low";
}

cv::Mat ycor_void_mask(const cv::Mat& labels_bgr) {
  cv::Mat vehicle;
  cv::inRange(labels_bgr, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), vehicle);
  return vehicle;
}

Mount ycor_mount(const cv::Mat& void_mask) {
  const cv::Mat centre = void_mask.colRange(void_mask.cols * 48 / 100, void_mask.cols * 52 / 100);
  int rows = 0;  // void rows up from the bottom, where most of the band is void
  while (rows < centre.rows &&
         2 * cv::countNonZero(centre.row(centre.rows - 1 - rows)) > centre.cols)
    ++rows;
  return rows * 20 >= void_mask.rows ? Mount::kHood : Mount::kLow;
}

EgoMasks build_ycor_ego_masks(const fs::path& ycor_dir, const fs::path& dir) {
  cv::Mat votes[2];
  int stills[2] = {0, 0};
  for (const auto& [iid, folder] : ycor_stills(ycor_dir)) {
    if (iid % 5 != 0) continue;  // the tuning split only
    const cv::Mat vehicle = ycor_void_mask(read_image(folder / "labels.png", cv::IMREAD_COLOR));
    const int m = static_cast<int>(ycor_mount(vehicle));
    if (votes[m].empty()) votes[m] = cv::Mat::zeros(vehicle.size(), CV_32S);
    if (vehicle.size() != votes[m].size())
      throw DatasetError("'" + folder.string() + "': labels differ in size from the others");
    cv::add(votes[m], vehicle / 255, votes[m], cv::noArray(), CV_32S);
    ++stills[m];
  }
  EgoMasks masks;
  fs::create_directories(dir);
  for (const Mount mount : {Mount::kHood, Mount::kLow}) {
    const int m = static_cast<int>(mount);
    if (!stills[m]) continue;
    cv::Mat vehicle = votes[m] * 2 > stills[m];
    const int radius = std::max(1, votes[m].rows / 100);
    cv::dilate(vehicle, vehicle,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * radius + 1, 2 * radius + 1}));
    masks.files[m] = dir / ("ego-mask-" + std::string(mount_name(mount)) + ".png");
    if (!cv::imwrite(masks.files[m].string(), vehicle))
      throw DatasetError("cannot write '" + masks.files[m].string() + "'");
    std::fprintf(stderr,
                 "eval: ego mask '%s' from the void labels of %d tuning stills (void in more than "
                 "half, dilated %d px): %.1f%% of the frame, %s\n",
                 mount_name(mount), stills[m], radius,
                 100.0 * cv::countNonZero(vehicle) / static_cast<double>(vehicle.total()),
                 masks.files[m].c_str());
  }
  return masks;
}

std::vector<SequenceSpec> open_protocols(const std::string& dataset, ProtocolOptions options,
                                         const std::vector<Protocol>& protocols,
                                         const std::string& selector) {
  std::vector<std::vector<SequenceSpec>> chosen;  // per protocol
  std::set<std::string> without_trail;            // the stills no-trail chose
  for (const Protocol protocol : protocols) {
    options.protocol = protocol;
    try {
      chosen.push_back(select(open_dataset(dataset, options), selector));
    } catch (const std::invalid_argument& e) {
      if (protocols.size() == 1) throw;
      throw std::invalid_argument(std::string(e.what()) + " (protocol " + protocol_name(protocol) +
                                  ")");
    }
    if (protocol == Protocol::kNoTrail)
      for (const SequenceSpec& spec : chosen.back()) without_trail.insert(spec.name);
  }
  std::vector<SequenceSpec> specs;
  for (std::size_t p = 0; p < protocols.size(); ++p)
    for (SequenceSpec& spec : chosen[p]) {
      if (protocols[p] == Protocol::kSway && without_trail.count(spec.name)) continue;
      if (protocols.size() > 1)
        spec.name = std::string(protocol_name(protocols[p])) + "/" + spec.name;
      specs.push_back(std::move(spec));
    }
  return specs;
}

std::vector<SequenceSpec> select(std::vector<SequenceSpec> specs, const std::string& selector) {
  std::stringstream terms(selector);
  for (std::string term; std::getline(terms, term, ',');) {
    const auto colon = term.find(':');
    const std::string head = term.substr(0, colon);
    const std::string arg = colon == std::string::npos ? "" : term.substr(colon + 1);
    std::vector<SequenceSpec> kept;
    auto keep_if = [&](auto predicate) {
      for (std::size_t i = 0; i < specs.size(); ++i)
        if (predicate(specs[i], i)) kept.push_back(std::move(specs[i]));
    };
    if ((head == "all" || head == "tune" || head == "report") && arg.empty()) {
      keep_if([&](const SequenceSpec& s, std::size_t) {
        return head == "all" || (head == "tune") == (s.key % 5 == 0);
      });
    } else if (head == "every" && !arg.empty()) {
      const auto second = arg.find(':');
      const int k = parse_count(arg.substr(0, second), term, 1);
      const int r = second == std::string::npos ? 0 : parse_count(arg.substr(second + 1), term, 0);
      if (r >= k) throw std::invalid_argument("selector term '" + term + "': need R < K");
      keep_if([&](const SequenceSpec& s, std::size_t) { return s.key % k == r; });
    } else if (head == "stride" && !arg.empty()) {
      const int k = parse_count(arg, term, 1);
      keep_if([&](const SequenceSpec&, std::size_t i) { return i % k == 0; });
    } else if (head == "first" && !arg.empty()) {
      const std::size_t n = parse_count(arg, term, 1);
      keep_if([&](const SequenceSpec&, std::size_t i) { return i < n; });
    } else if (head == "name" && !arg.empty()) {
      keep_if([&](const SequenceSpec& s, std::size_t) { return s.name == arg; });
    } else {
      throw std::invalid_argument("selector term '" + term +
                                  "' is not one of all, tune, report, every:K[:R], stride:K, "
                                  "first:N, name:NAME");
    }
    specs = std::move(kept);
  }
  if (specs.empty()) throw std::invalid_argument("selector '" + selector + "' selects nothing");
  return specs;
}

cv::Mat ycor_trail_mask(const cv::Mat& labels_bgr) {
  cv::Mat smooth, rough;
  cv::inRange(labels_bgr, cv::Scalar(153, 176, 178), cv::Scalar(153, 176, 178), smooth);
  cv::inRange(labels_bgr, cv::Scalar(30, 76, 156), cv::Scalar(30, 76, 156), rough);
  return smooth | rough;
}

void export_sequence(const Sequence& sequence, const fs::path& dir) {
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "masks");
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", t);
    if (!cv::imwrite((dir / "frames" / name).string(), sequence.frames[t]) ||
        !cv::imwrite((dir / "masks" / name).string(), sequence.trails[t]))
      throw DatasetError("cannot write sequence images under '" + dir.string() + "'");
  }
}

}  // namespace trailswarm::eval
