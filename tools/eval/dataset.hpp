// Evaluation data: datasets (YCOR stills, folders of labelled sequences), the protocols that turn
// them into sequences (sway, static, runs), selectors that choose a subset, and the export of
// sequences in the generic `seq:` format.
//
//   ycor:<dir>  <dir> (or <dir>/train, <dir>/valid) holds iidNNNNNN/rgb.jpg and labels.png;
//               runs.csv (in <dir> or its parent) groups consecutive iids into runs.
//   seq:<dir>   one subfolder per sequence with frames/ and masks/ (same file names, or the
//               frame's name with .png); masks 8-bit, non-zero = trail; name order.
//   redtail:<dir>  stills without masks and DERIVED_labels.csv, which gives the side of the frame
//               each still's trail is on (side.hpp): one sequence per still, in the labels' order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tools/eval/side.hpp"
#include "tools/eval/sway.hpp"

namespace trailswarm::eval {

// A dataset that cannot be read (missing folder or file, undecodable image, size mismatch).
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Sequence {
  std::vector<cv::Mat> frames;  // CV_8UC3 BGR
  std::vector<cv::Mat> trails;  // CV_8UC1, 255 = trail, frame size; empty: no masks (redtail:)
  // Per frame, frames since its view began: t, or since the last cut (protocol cut). Empty: t.
  std::vector<int> view_frame;
  // The ego vehicle (eval --ego-mask): CV_8UC1 at frame size, 255 on the vehicle, and the file
  // the detector reads it from (frame.ego_mask). Empty: none. The scoring ignores its pixels.
  cv::Mat ego_mask;
  std::string ego_mask_file;
  // Per frame of a view that moves over a still (sway, cut, no-trail): frame pixels -> the
  // still's coordinates scaled to [0, 1]. Empty: every frame is its still.
  std::vector<cv::Matx33d> to_still;
  std::optional<Side> side;  // redtail: the side its labels give the trail (side.hpp)
};

// A sequence not yet loaded: load() reads (and for sway, generates) its frames.
struct SequenceSpec {
  std::string name;
  int key = 0;  // what selectors test: the iid (YCOR stills), run number (YCOR runs), position
  std::function<Sequence()> load;
};

//   sway      each still as a sequence seen by a swaying virtual camera (sway.hpp)
//   static    each still repeated
//   runs      YCOR's consecutive iids (runs.csv) as low-frame-rate sequences
//   no-trail  the stills with under 0.1% trail (class_fractions.csv) as sway sequences
//   cut       each still with a trail swayed for `frames` frames, then a cut to a still without
//             a trail (chosen by iid) for `frames` frames, then back to the first still's sway
enum class Protocol { kSway, kStatic, kRuns, kNoTrail, kCut };
Protocol parse_protocol(const std::string& name);  // throws std::invalid_argument
const char* protocol_name(Protocol protocol);
// A comma-separated list of protocols; throws std::invalid_argument for an unknown one or one
// listed twice.
std::vector<Protocol> parse_protocols(const std::string& list);

struct ProtocolOptions {
  Protocol protocol = Protocol::kSway;
  SwayOptions sway;  // sway: its frames, size and seed; static: frames (the still's own size)
  // The ego vehicle (protocols static and runs only: the others' virtual camera moves it): ""
  // none; a file: that mask for every sequence; "auto" (ycor:): a mask per camera mount, from
  // the void labels of the tuning split's stills (build_ycor_ego_masks), written to ego_mask_dir
  // (empty: a folder in the temporary directory named after the process, removed with the last
  // of the sequences opened).
  std::string ego_mask;
  std::filesystem::path ego_mask_dir;
};

// YCOR's two camera mounts: one sees the vehicle's hood over the bottom ~10% of the rows, the
// other only a sliver. A still's mount is "hood" when void covers at least 5% of the rows at
// the bottom centre.
enum class Mount { kHood, kLow };
const char* mount_name(Mount mount);
// YCOR labels (BGR) -> void mask (255 where the label is void: mostly the vehicle).
cv::Mat ycor_void_mask(const cv::Mat& labels_bgr);
Mount ycor_mount(const cv::Mat& void_mask);

// The "auto" ego masks: per mount, the pixels void in more than half of the mount's tuning stills
// (iid % 5 == 0), dilated by 1% of the height. Writes dir/ego-mask-<mount>.png (a mount without
// tuning stills gets none) and says on stderr what it built.
struct EgoMasks {
  std::filesystem::path files[2];  // by Mount; empty: none
  // With ProtocolOptions::ego_mask_dir empty, the temporary folder of the files: removed when
  // the last copy of these masks (the sequences' loaders hold one each) is gone.
  std::shared_ptr<const void> temporary_folder;
};
EgoMasks build_ycor_ego_masks(const std::filesystem::path& ycor_dir,
                              const std::filesystem::path& dir);

// "ycor:<dir>", "seq:<dir>" or "redtail:<dir>" (protocols static, its default, and sway; the
// sway's output size is options.sway.size). Throws DatasetError when the data are missing and
// std::invalid_argument for an unknown kind or a protocol the dataset cannot serve.
std::vector<SequenceSpec> open_dataset(const std::string& dataset, const ProtocolOptions& options);

// Several protocols in one report (e.g. trail views beside views without a trail): each
// protocol's sequences (options.protocol is set to each in turn) chosen by the selector, in the
// list's order; with more than one protocol each name is prefixed "protocol/". A still that
// no-trail chose is left out of sway, whose sequence of it is the same: each view is scored once.
// Throws as open_dataset and select do, a selection that is empty naming its protocol.
std::vector<SequenceSpec> open_protocols(const std::string& dataset, ProtocolOptions options,
                                         const std::vector<Protocol>& protocols,
                                         const std::string& selector);

// Keeps the sequences a selector chooses, in order. Terms separated by commas apply in turn:
//   all | tune (key % 5 == 0) | report (key % 5 != 0) | every:K[:R] (key % K == R)
//   | stride:K (every K-th of those left) | first:N | name:NAME
// Throws std::invalid_argument for a malformed selector or an empty result.
std::vector<SequenceSpec> select(std::vector<SequenceSpec> specs, const std::string& selector);

// YCOR labels (BGR) -> trail mask (255 = smooth or rough trail).
cv::Mat ycor_trail_mask(const cv::Mat& labels_bgr);

// Writes <dir>/<name>/frames/NNNNNN.png and masks/NNNNNN.png.
void export_sequence(const Sequence& sequence, const std::filesystem::path& dir);

}  // namespace trailswarm::eval
