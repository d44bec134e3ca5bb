// The Python module `trailswarm`: Config, Detector and its Result, and the success metric over
// sequences of (frame, trail mask) pairs. Frames are NumPy uint8 arrays of shape (H, W, 3), BGR,
// as OpenCV's Python bindings return them; results are copied out, so they stay valid.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <trailswarm/trailswarm.hpp>

#include <cstring>
#include <string>

#include "tools/demo_sequence.hpp"
#include "tools/success_metric.hpp"

namespace py = pybind11;
using namespace trailswarm;

namespace {

// A view of a NumPy image as a cv::Mat (no copy; the array must outlive it), read only.
// channels 0: (H, W).
cv::Mat as_mat(py::array& array, const char* what, int channels) {
  if (!array) throw py::value_error(std::string(what) + " must be a NumPy array");
  const bool u8 = py::isinstance<py::array_t<std::uint8_t>>(array);
  const bool f32 = channels == 0 && py::isinstance<py::array_t<float>>(array);
  const bool shape_ok =
      channels ? array.ndim() == 3 && array.shape(2) == channels : array.ndim() == 2;
  if (!(u8 || f32) || !shape_ok) {
    const std::string expected =
        channels ? "a uint8 array of shape (H, W, 3), BGR" : "a uint8 or float32 array (H, W)";
    throw py::value_error(std::string(what) + " must be " + expected + ", got " +
                          py::str(array.dtype()).cast<std::string>() + " with shape " +
                          py::str(array.attr("shape")).cast<std::string>());
  }
  array = py::array::ensure(array, py::array::c_style);  // slices and views become contiguous
  const int type = f32 ? CV_32F : CV_8UC(channels ? channels : 1);
  return cv::Mat(static_cast<int>(array.shape(0)), static_cast<int>(array.shape(1)), type,
                 const_cast<void*>(array.data()));  // only read: read-only arrays are fine
}

template <typename T>
py::array_t<T> to_numpy(const cv::Mat& mat) {
  py::array_t<T> out({mat.rows, mat.cols});
  for (int y = 0; y < mat.rows; ++y)
    std::memcpy(out.mutable_data(y, 0), mat.ptr<T>(y), mat.cols * sizeof(T));
  return out;
}

// A mask the detector made as an array, or None for one not asked for (output.masks).
py::object mask_or_none(const cv::Mat& mask) {
  return mask.empty() ? py::object(py::none()) : py::object(to_numpy<std::uint8_t>(mask));
}

// An outline's points (x, y) as a float32 array of shape (n, 2).
py::array_t<float> to_numpy(const std::vector<cv::Point2f>& points) {
  static_assert(sizeof(cv::Point2f) == 2 * sizeof(float));
  py::array_t<float> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  if (!points.empty())
    std::memcpy(out.mutable_data(), points.data(), points.size() * sizeof(cv::Point2f));
  return out;
}

// The trail model's outline (TrailOutline) as Python values.
struct Trail {
  bool present;
  float probability;
  float answer_probability;
  double curvature;
  py::array_t<float> centre, left, right;        // (n, 2): (x, y), bottom row first
  py::array_t<float> median_left, median_right;  // (m, 2), m = n or 0: a two-track's median
};

// What process() returns: a copy of the FrameResult and of the debug maps, as Python values.
struct Result {
  int frame_index;
  bool found;
  py::tuple centroid, centroid_map;  // (x, y): input-frame pixels, map pixels
  double orientation_deg;
  double area;  // input-frame pixels
  int area_map_px;
  float max_activation;
  bool motion_ok, learned;
  // uint8 arrays, 255 inside the blob and the trail region, or None (output.masks)
  py::object mask, mask_map, region, region_map;
  double region_area;      // input-frame pixels
  py::object heading_deg;  // float, or None
  float confidence;
  Trail trail;
  py::array_t<double> homography;
  py::dict maps, times;
};

Result make_result(const FrameResult& r, const DebugMaps& m) {
  Result out{r.frame_index,
             r.found,
             py::make_tuple(r.centroid_input.x, r.centroid_input.y),
             py::make_tuple(r.centroid_map.x, r.centroid_map.y),
             r.orientation_deg,
             r.area_input_px,
             r.area_map_px,
             r.max_activation,
             r.motion_ok,
             r.learned,
             mask_or_none(r.mask_input),
             mask_or_none(r.mask_map),
             mask_or_none(r.region_input),
             mask_or_none(r.region_map),
             r.region_area_input_px,
             r.heading_deg ? py::object(py::float_(*r.heading_deg)) : py::object(py::none()),
             r.confidence,
             {r.trail.present, r.trail.probability, r.trail.answer_probability, r.trail.curvature,
              to_numpy(r.trail.centre), to_numpy(r.trail.left), to_numpy(r.trail.right),
              to_numpy(r.trail.median_left), to_numpy(r.trail.median_right)},
             to_numpy<double>(cv::Mat(r.homography)),
             {},
             {}};
  const std::pair<const char*, const cv::Mat*> maps[] = {
      {"conspicuity_intensity", &m.conspicuity_intensity},
      {"conspicuity_colour", &m.conspicuity_colour},
      {"backprojection", &m.backprojection},
      {"pheromone_intensity", &m.pheromone_intensity},
      {"pheromone_colour", &m.pheromone_colour},
      {"saliency", &m.saliency},
      {"field", &m.field}};
  for (const auto& [name, map] : maps) out.maps[name] = to_numpy<float>(*map);
  // Signed, and only with the trail model (trail.enabled): None without it.
  out.maps["trail_evidence"] =
      m.trail_evidence.empty() ? py::object(py::none()) : to_numpy<float>(m.trail_evidence);
  const StageTimes& t = r.times;
  const std::pair<const char*, double> times[] = {{"conspicuity", t.conspicuity},
                                                  {"appearance", t.appearance},
                                                  {"motion", t.motion},
                                                  {"swarm", t.swarm},
                                                  {"field", t.field},
                                                  {"output", t.output},
                                                  {"trail", t.trail},
                                                  {"learning", t.learning},
                                                  {"total", t.total}};
  for (const auto& [name, ms] : times) out.times[name] = ms;
  return out;
}

// Python values as JSON, which Config::parse reads.
std::string to_json(const py::handle& value) {
  if (py::isinstance<py::dict>(value)) {
    std::string s;
    for (const auto& [key, item] : value.cast<py::dict>())
      s += (s.empty() ? "" : ", ") + to_json(py::str(key)) + ": " + to_json(item);
    return "{" + s + "}";
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string s;
    for (const auto& item : value) s += (s.empty() ? "" : ", ") + to_json(item);
    return "[" + s + "]";
  }
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

// None (defaults), a Config, a dict (nested {"swarm": {"rounds": 50}} or dotted
// {"swarm.rounds": 50}) or a path to a YAML/JSON file.
Config to_config(const py::object& source) {
  if (source.is_none()) return Config{};
  if (py::isinstance<Config>(source)) return source.cast<Config>();
  if (py::isinstance<py::dict>(source)) return Config::parse(to_json(source), "json");
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__"))
    return Config::load(py::module_::import("os").attr("fspath")(source).cast<std::string>());
  throw py::type_error("config must be None, a Config, a dict or a path to a YAML/JSON file");
}

// The configuration as a nested dict of Python values, the shape of the YAML dump.
py::dict to_dict(const Config& config) {
  py::dict out;
  for (const ParamInfo& p : parameter_table()) {
    const std::string text = p.get(config);
    py::object value;
    if (p.type == "int")
      value = py::int_(std::stoll(text));
    else if (p.type == "float")
      value = py::float_(std::stod(text));
    else if (p.type == "bool")
      value = py::bool_(text == "true");
    else if (p.type == "int list" || p.type == "text")  // both dumped as JSON-compatible YAML
      value = py::module_::import("json").attr("loads")(text);
    else
      value = py::str(text);
    const auto dot = p.key.find('.');
    if (dot == std::string::npos) {
      out[p.key.c_str()] = value;
      continue;
    }
    const py::str section(p.key.substr(0, dot));
    if (!out.contains(section)) out[section] = py::dict();
    out[section].cast<py::dict>()[py::str(p.key.substr(dot + 1))] = value;
  }
  return out;
}

Result process(Detector& detector, py::array frame, const py::object& saliency) {
  const cv::Mat bgr = as_mat(frame, "frame", 3);
  py::array saliency_array;
  cv::Mat external;
  if (!saliency.is_none()) {
    saliency_array = py::array::ensure(saliency);
    external = as_mat(saliency_array, "saliency", 0);
  }
  const FrameResult* r;
  {
    py::gil_scoped_release unlocked;
    r = external.empty() ? &detector.process(bgr) : &detector.process(bgr, external);
  }
  return make_result(*r, detector.debug_maps());
}

// Runs a fresh detector over (frame, trail mask) pairs and scores every frame after warm_up.
SuccessTally evaluate(const py::iterable& sequence, const py::object& config, int warm_up,
                      double min_trail_fraction) {
  Config scored = to_config(config);
  scored.output.masks = OutputMasks::kInput;  // the blob is scored at the frame's size
  Detector detector(scored);
  SuccessTally tally;
  int index = 0;
  for (const py::handle& item : sequence) {
    const auto pair = item.cast<py::tuple>();
    if (pair.size() != 2) throw py::value_error("evaluate expects (frame, trail mask) pairs");
    py::array frame = py::array::ensure(pair[0]), trail_array = py::array::ensure(pair[1]);
    const cv::Mat bgr = as_mat(frame, "frame", 3), trail = as_mat(trail_array, "trail mask", 0);
    if (trail.size() != bgr.size() || trail.type() != CV_8U)
      throw py::value_error("trail mask must be uint8 and the frame's size");
    py::gil_scoped_release unlocked;
    const FrameResult& r = detector.process(bgr);
    if (index++ >= warm_up)
      tally.add(score_frame(r.mask_input, r.found, trail, min_trail_fraction), r.found);
  }
  return tally;
}

}  // namespace

PYBIND11_MODULE(trailswarm, m) {
  m.doc() = "Real-time natural-trail detection (adaptive swarm-based detector).";
  m.attr("__version__") = std::string(trailswarm::version());  // as `trailswarm --version`
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Config>(m, "Config", "Every parameter of the detector; see docs/config.md.")
      .def(py::init(&to_config), py::arg("source") = py::none(),
           "Defaults, or a dict (nested or dotted keys) / a YAML or JSON file merged over them.")
      .def_static("load", &Config::load, py::arg("path"), "Reads a .yaml, .yml or .json file.")
      .def_static("parse", &Config::parse, py::arg("text"), py::arg("format") = "yaml")
      .def("dump", &Config::dump, "Every parameter as commented YAML (loadable again).")
      .def("to_dict", &to_dict, "Every parameter as a nested dict (Config(d) reads it back).")
      .def("__eq__", [](const Config& a, const Config& b) { return a.dump() == b.dump(); })
      .def("__repr__", [](const Config& c) {
        return "Config(" + py::repr(to_dict(c)).cast<std::string>() + ")";
      });

  py::class_<Result>(m, "Result", "One frame's detection; arrays are copies.")
      .def_readonly("frame_index", &Result::frame_index)
      .def_readonly("found", &Result::found,
                    "a trail is in view (trail.present) and a blob of the field F above the "
                    "threshold exists")
      .def_readonly("centroid", &Result::centroid, "(x, y) of the blob, input-frame pixels")
      .def_readonly("centroid_map", &Result::centroid_map, "(x, y) of the blob, map pixels")
      .def_readonly("orientation_deg", &Result::orientation_deg,
                    "principal axis: 0 straight up the image, positive leaning right")
      .def_readonly("area", &Result::area, "blob area, input-frame pixels")
      .def_readonly("area_map_px", &Result::area_map_px)
      .def_readonly("max_activation", &Result::max_activation, "max of the field F")
      .def_readonly("motion_ok", &Result::motion_ok)
      .def_readonly("learned", &Result::learned)
      .def_readonly("mask", &Result::mask,
                    "uint8 (H, W) at input size, 255 inside the blob; None unless "
                    "output.masks is input (the default)")
      .def_readonly("mask_map", &Result::mask_map,
                    "uint8 at map size; None with output.masks: none")
      .def_readonly("region", &Result::region,
                    "uint8 (H, W) at input size, 255 inside the trail region: the trail "
                    "model's shape, all 0 without a trail (trail.enabled: false: the blob grown "
                    "through the pixels whose learned trail colour B, or F, exceeds "
                    "output.region_threshold); None unless output.masks is input")
      .def_readonly("region_map", &Result::region_map,
                    "uint8 at map size; None with output.masks: none")
      .def_readonly("region_area", &Result::region_area, "region area, input-frame pixels")
      .def_readonly("heading_deg", &Result::heading_deg,
                    "the trail's direction from the centreline of the region (the trail's "
                    "shape) over the lower two thirds of the rows: 0 straight up the image, "
                    "positive leaning right; None without 5 region rows there")
      .def_readonly("confidence", &Result::confidence,
                    "in [0, 1]: the probability that the answer is right, that a trail is in view "
                    "and the blob lies on it (trail.probability * trail.answer_probability); "
                    "trail.enabled: false: the trail evidence, 0 without a blob or a learned "
                    "colour model")
      .def_readonly("trail", &Result::trail, "the trail model's shape and presence")
      .def_readonly("homography", &Result::homography, "3x3 H_{t-1 -> t}, map coordinates")
      .def_readonly("maps", &Result::maps,
                    "float32 maps at map size: conspicuity_intensity (C^I), conspicuity_colour "
                    "(C^C), backprojection (B), pheromone_intensity (P^I), pheromone_colour "
                    "(P^C), saliency (S), field (F), in [0, 1]; trail_evidence (the trail "
                    "model's evidence E, any sign; None with trail.enabled: false)")
      .def_readonly("times", &Result::times,
                    "milliseconds per stage (conspicuity, appearance, motion, swarm, field, "
                    "output, trail, learning) and total")
      .def("__repr__", [](const Result& r) {
        return "<trailswarm.Result frame " + std::to_string(r.frame_index) +
               (r.found ? " found, centroid " + py::repr(r.centroid).cast<std::string>()
                        : std::string(" not found")) +
               ">";
      });

  py::class_<Trail>(m, "TrailOutline",
                    "The trail as one shape, in input-frame pixels; arrays are copies.")
      .def_readonly("present", &Trail::present, "a trail is judged to be in view")
      .def_readonly("probability", &Trail::probability,
                    "the probability that a trail is in view, in [0, 1]")
      .def_readonly("answer_probability", &Trail::answer_probability,
                    "the probability that the paper's blob lies on the trail, given a trail is "
                    "in view, in [0, 1]")
      .def_readonly("curvature", &Trail::curvature,
                    "the centreline's curvature at the bottom of the frame, 1 / input pixel: "
                    "positive when the trail bends right as it goes up; 0 for none")
      .def_readonly("centre", &Trail::centre,
                    "float32 (n, 2): (x, y) of the centreline, one point per map row of the "
                    "trail, the bottom of the frame first, clipped to the frame; (0, 2) without "
                    "a trail")
      .def_readonly("left", &Trail::left, "float32 (n, 2): the left edge, as centre")
      .def_readonly("right", &Trail::right, "float32 (n, 2): the right edge, as centre")
      .def_readonly("median_left", &Trail::median_left,
                    "float32 (n, 2): the left edge of a two-track trail's grass median, which "
                    "is not part of the region, on the rows of centre; (0, 2) without a median")
      .def_readonly("median_right", &Trail::median_right,
                    "float32 (n, 2): the right edge of the median, as median_left")
      .def("__repr__", [](const Trail& t) {
        return "<trailswarm.TrailOutline " + std::string(t.present ? "present" : "absent") +
               ", probability " + cv::format("%.2f", t.probability) + ", " +
               std::to_string(t.centre.shape(0)) + " rows>";
      });

  py::class_<Detector>(m, "Detector", "The trail detector: one object per camera stream.")
      .def(py::init([](const py::object& config) { return Detector(to_config(config)); }),
           py::arg("config") = py::none(), "config: None, a Config, a dict or a file path.")
      .def("process", &process, py::arg("frame"), py::arg("saliency") = py::none(),
           "Detects the trail in a uint8 BGR frame (H, W, 3) of any size; an optional external "
           "saliency map (float32 in [0,1] or uint8) replaces the swarm.")
      .def("reset", &Detector::reset, "Forgets the sequence (field, appearance, motion).")
      .def_property_readonly("config", &Detector::config);

  py::class_<FrameScore>(m, "FrameScore")
      .def_readonly("counted", &FrameScore::counted, "the ground truth holds enough trail")
      .def_readonly("success", &FrameScore::success, "a blob exists and lies inside the trail")
      .def_readonly("inside_fraction", &FrameScore::inside_fraction);
  py::class_<SuccessTally>(m, "SuccessTally")
      .def_readonly("counted", &SuccessTally::counted)
      .def_readonly("successes", &SuccessTally::successes)
      .def_readonly("uncounted", &SuccessTally::uncounted)
      .def_readonly("false_alarms", &SuccessTally::false_alarms)
      .def_property_readonly("rate_percent", &SuccessTally::rate_percent)
      .def("__repr__", [](const SuccessTally& t) {
        return "<trailswarm.SuccessTally " + std::to_string(t.successes) + " of " +
               std::to_string(t.counted) + ">";
      });

  m.def(
      "score_frame",
      [](py::array mask, bool found, py::array trail, double min_trail_fraction) {
        return score_frame(as_mat(mask, "mask", 0), found, as_mat(trail, "trail", 0),
                           min_trail_fraction);
      },
      py::arg("mask"), py::arg("found"), py::arg("trail"), py::arg("min_trail_fraction") = 0.01,
      "The paper's success test for one frame: the blob lies entirely inside the trail.");
  m.def("evaluate", &evaluate, py::arg("sequence"), py::arg("config") = py::none(),
        py::arg("warm_up") = 0, py::arg("min_trail_fraction") = 0.01,
        "Runs a fresh detector over (frame, trail mask) pairs, e.g. zip(frames, masks), and "
        "tallies the success of every frame after the first warm_up.");

  py::class_<demo::DemoSequence>(m, "DemoSequence",
                                 "The embedded procedural trail sequence: (frame, trail) pairs.")
      .def(py::init([](int frames, std::uint32_t seed) {
             return demo::DemoSequence(demo::DemoOptions{frames, {640, 480}, seed});
           }),
           py::arg("frames") = 240, py::arg("seed") = 7)
      .def("__len__", &demo::DemoSequence::size)
      .def("__getitem__", [](const demo::DemoSequence& s, int index) {
        const demo::DemoFrame f = s.frame(index);
        py::array_t<std::uint8_t> bgr({f.bgr.rows, f.bgr.cols, 3});
        std::memcpy(bgr.mutable_data(), f.bgr.data, f.bgr.total() * 3);
        return py::make_tuple(bgr, to_numpy<std::uint8_t>(f.trail));
      });
}
