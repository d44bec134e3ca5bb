// The configuration: defaults, the parameter table, dump/parse round trips, YAML and JSON files,
// and the rejection of every kind of invalid input with a ConfigError naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>
#include <trailswarm/config.hpp>

namespace trailswarm {
namespace {

namespace fs = std::filesystem;

// The ConfigError message for the text; records a failure when nothing is thrown.
std::string parse_error(const std::string& text, const std::string& format = "yaml") {
  try {
    Config::parse(text, format);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

std::string load_error(const std::string& path) {
  try {
    Config::load(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError loading " << path;
  return "";
}

#define EXPECT_MENTIONS(message, part) \
  EXPECT_NE(std::string(message).find(part), std::string::npos) << "message: " << (message)

class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trailswarm_test_config_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  fs::path dir_;
};

TEST(Config, DefaultsValidate) {
  const Config config;
  EXPECT_NO_THROW(config.validate());
  EXPECT_TRUE(config.adaptive());
}

TEST(Config, ParameterTableRowsAreComplete) {
  const auto& table = parameter_table();
  ASSERT_GT(table.size(), 40u);
  std::set<std::string> keys;
  const std::set<std::string> tags = {"paper", "proposed", "engine"};
  const std::set<std::string> types = {"int", "float", "bool", "enum", "int list", "text"};
  const Config defaults;
  for (const auto& p : table) {
    EXPECT_FALSE(p.key.empty());
    EXPECT_FALSE(p.type.empty()) << p.key;
    EXPECT_FALSE(p.range.empty()) << p.key;
    EXPECT_FALSE(p.tag.empty()) << p.key;
    EXPECT_FALSE(p.description.empty()) << p.key;
    EXPECT_TRUE(tags.count(p.tag)) << p.key << " tag " << p.tag;
    EXPECT_TRUE(types.count(p.type)) << p.key << " type " << p.type;
    ASSERT_TRUE(p.get) << p.key;
    EXPECT_FALSE(p.get(defaults).empty()) << p.key;
    EXPECT_TRUE(keys.insert(p.key).second) << "duplicate key " << p.key;
  }
  for (const char* key :
       {"model", "seed", "frame.map_width", "swarm.rounds", "swarm.lambda", "field.input_gain",
        "conspicuity.centre_levels", "appearance.update", "output.threshold"})
    EXPECT_TRUE(keys.count(key)) << key;
}

TEST(Config, DumpOfDefaultsReparsesToTheSameDump) {
  const Config config;
  const std::string text = config.dump();
  const Config again = Config::parse(text);
  EXPECT_EQ(again.dump(), text);
  for (const auto& p : parameter_table()) EXPECT_MENTIONS(text, p.range);
}

TEST(Config, DumpOfChangedValuesRoundTrips) {
  Config config;
  config.model = Model::kBase;
  config.seed = 12345;
  config.frame.map_width = 80;
  config.frame.map_height = 60;
  config.conspicuity.centre_levels = {1, 2, 4};
  config.conspicuity.normalisation = Normalisation::kMinMax;
  config.swarm.rounds = 7;
  config.swarm.lambda = 0.123456789f;
  config.motion.enabled = false;
  config.field.input_gain = 1.0f / 3.0f;
  config.field.resting_level = -0.25f;
  config.appearance.update = ReferenceUpdate::kPrinted;
  config.output.threshold_mode = BlobThreshold::kRelative;
  const std::string text = config.dump();
  const Config again = Config::parse(text);
  EXPECT_EQ(again.dump(), text);
  EXPECT_EQ(again.model, Model::kBase);
  EXPECT_EQ(again.seed, 12345);
  EXPECT_EQ(again.frame.map_width, 80);
  EXPECT_EQ(again.conspicuity.centre_levels, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(again.conspicuity.normalisation, Normalisation::kMinMax);
  EXPECT_EQ(again.swarm.rounds, 7);
  EXPECT_EQ(again.swarm.lambda, config.swarm.lambda);  // bit-exact float
  EXPECT_FALSE(again.motion.enabled);
  EXPECT_EQ(again.field.input_gain, config.field.input_gain);
  EXPECT_EQ(again.field.resting_level, -0.25f);
  EXPECT_EQ(again.appearance.update, ReferenceUpdate::kPrinted);
  EXPECT_EQ(again.output.threshold_mode, BlobThreshold::kRelative);
  EXPECT_NE(text, Config().dump());
}

TEST(Config, EmptyYamlKeepsTheDefaults) {
  EXPECT_EQ(Config::parse("").dump(), Config().dump());
  EXPECT_EQ(Config::parse("# nothing but a comment\n").dump(), Config().dump());
}

TEST(Config, JsonTextParses) {
  const Config c =
      Config::parse(R"({"swarm": {"iterations": 33}, "motion": {"enabled": false}})", "json");
  EXPECT_EQ(c.swarm.iterations, 33);
  EXPECT_FALSE(c.motion.enabled);
  EXPECT_EQ(c.swarm.rounds, Config().swarm.rounds);  // untouched
}

TEST(Config, FileTestValuesDifferFromTheDefaults) {
  // The file tests below only prove something if their values are not the defaults.
  const Config d;
  EXPECT_NE(d.model, Model::kBase);
  EXPECT_NE(d.swarm.rounds, 17);
  EXPECT_NE(d.swarm.lambda, 0.25f);
  EXPECT_NE(d.field.input_gain, 0.75f);
  EXPECT_NE(d.conspicuity.centre_levels, (std::vector<int>{1, 2}));
  EXPECT_NE(d.conspicuity.normalisation, Normalisation::kMinMax);
  EXPECT_TRUE(d.motion.enabled);
  EXPECT_NE(d.swarm.iterations, 33);
  EXPECT_NE(d.seed, 9);
}

TEST_F(ConfigFiles, YamlFileLoads) {
  const std::string path = write("run.yaml",
                                 "model: base\n"
                                 "swarm:\n"
                                 "  rounds: 17\n"
                                 "  lambda: 0.25\n"
                                 "field:\n"
                                 "  input_gain: 0.75\n"
                                 "conspicuity:\n"
                                 "  centre_levels: [1, 2]\n"
                                 "  normalisation: minmax\n"
                                 "motion:\n"
                                 "  enabled: false\n");
  const Config c = Config::load(path);
  EXPECT_EQ(c.model, Model::kBase);
  EXPECT_FALSE(c.adaptive());
  EXPECT_EQ(c.swarm.rounds, 17);
  EXPECT_FLOAT_EQ(c.swarm.lambda, 0.25f);
  EXPECT_FLOAT_EQ(c.field.input_gain, 0.75f);
  EXPECT_EQ(c.conspicuity.centre_levels, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.conspicuity.normalisation, Normalisation::kMinMax);
  EXPECT_FALSE(c.motion.enabled);
  // Absent keys keep their defaults.
  const Config defaults;
  EXPECT_EQ(c.swarm.iterations, defaults.swarm.iterations);
  EXPECT_EQ(c.conspicuity.surround_deltas, defaults.conspicuity.surround_deltas);
  EXPECT_EQ(c.field.resting_level, defaults.field.resting_level);
  EXPECT_EQ(c.seed, defaults.seed);
}

TEST_F(ConfigFiles, YmlExtensionLoads) {
  EXPECT_EQ(Config::load(write("run.yml", "seed: 9\n")).seed, 9);
}

TEST_F(ConfigFiles, JsonFileLoads) {
  const std::string path = write("run.json", R"({
  "model": "base",
  "swarm": {"rounds": 17, "lambda": 0.25},
  "field": {"input_gain": 0.75},
  "conspicuity": {"centre_levels": [1, 2]}
})");
  const Config c = Config::load(path);
  EXPECT_EQ(c.model, Model::kBase);
  EXPECT_EQ(c.swarm.rounds, 17);
  EXPECT_FLOAT_EQ(c.swarm.lambda, 0.25f);
  EXPECT_FLOAT_EQ(c.field.input_gain, 0.75f);
  EXPECT_EQ(c.conspicuity.centre_levels, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.swarm.iterations, Config().swarm.iterations);
}

TEST_F(ConfigFiles, DumpWrittenToAFileLoadsBack) {
  Config config;
  config.swarm.rounds = 42;
  const std::string path = write("dumped.yaml", config.dump());
  EXPECT_EQ(Config::load(path).dump(), config.dump());
}

// ---- the YAML subset and JSON reader (core/config_text.cpp) ----------------------------------

TEST(ConfigText, YamlFormsUsersWrite) {
  const Config c = Config::parse(
      "%YAML 1.2\n---\n"
      "model: 'base'          # quoted enum, trailing comment\n"
      "swarm:   # a section\n"
      "    rounds: +17\n"
      "    lambda: 2.5e-1\n"
      "conspicuity:\n"
      "  centre_levels:\n"
      "  - 1\n"
      "  - 2\n"
      "  surround_deltas:\n"
      "      - 3\n"
      "motion:\r\n"
      "  enabled: False\r\n"
      "field.input_gain: .75\n"
      "...\n");
  EXPECT_EQ(c.model, Model::kBase);
  EXPECT_EQ(c.swarm.rounds, 17);
  EXPECT_EQ(c.swarm.lambda, 0.25f);
  EXPECT_EQ(c.conspicuity.centre_levels, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.conspicuity.surround_deltas, (std::vector<int>{3}));
  EXPECT_FALSE(c.motion.enabled);
  EXPECT_EQ(c.field.input_gain, 0.75f);
}

TEST(ConfigText, ALaterKeyOverridesAnEarlierOne) {
  EXPECT_EQ(Config::parse("swarm:\n  rounds: 5\nswarm.rounds: 9\n").swarm.rounds, 9);
  EXPECT_EQ(Config::parse(R"({"seed": 4, "seed": 8})", "json").seed, 8);
}

TEST(ConfigText, YamlErrorsNameTheLine) {
  EXPECT_MENTIONS(parse_error("seed: 3\nswarm:\n\trounds: 3\n"), "line 3: tab");
  EXPECT_MENTIONS(parse_error("swarm:\n    rounds: 3\n  lambda: 0.5\n"), "line 3");
  EXPECT_MENTIONS(parse_error("seed: 3\n  rounds: 3\n"), "line 2: unexpected indentation");
  EXPECT_MENTIONS(parse_error("seed 3\n"), "line 1: expected 'key: value'");
  EXPECT_MENTIONS(parse_error("seed: 3\n---\nseed: 4\n"), "second document");
  EXPECT_MENTIONS(parse_error("--- seed: 4\n"), "content after a document marker");
  EXPECT_MENTIONS(parse_error("seed: &a 3\n"), "anchors");
  EXPECT_MENTIONS(parse_error("model: \"base\n"), "unterminated");
  EXPECT_MENTIONS(parse_error("seed: 3 4: 5\n"), "unexpected ':'");
  EXPECT_MENTIONS(parse_error("conspicuity:\n  centre_levels: [1, , 2]\n"), "empty list item");
  EXPECT_MENTIONS(parse_error("conspicuity:\n  centre_levels: [1, [2]]\n"), "nested lists");
  EXPECT_MENTIONS(parse_error("- 1\n- 2\n"), "not a list");
  EXPECT_MENTIONS(parse_error(std::string("seed: 3\0\n", 9)), "control character");
}

TEST(ConfigText, TypeErrorsNameTheKeyAndLine) {
  const std::string e = parse_error("seed: 3\nswarm:\n  rounds: \"7\"\n");
  EXPECT_MENTIONS(e, "swarm.rounds");
  EXPECT_MENTIONS(e, "integer");
  EXPECT_MENTIONS(e, "(line 3)");
  EXPECT_MENTIONS(parse_error("swarm: 3\n"), "is a section");
  EXPECT_MENTIONS(parse_error("seed: 99999999999999999999\n"), "out of range");
  EXPECT_MENTIONS(parse_error("swarm:\n  lambda: 1e999\n"), "out of range");
  EXPECT_MENTIONS(parse_error("swarm:\n  lambda: inf\n"), "expected a number");
  EXPECT_MENTIONS(parse_error("swarm:\n  lambda:\n"), "expected a number");
}

TEST(ConfigText, JsonEscapesAndErrors) {
  EXPECT_EQ(Config::parse(R"({"model": "\u0062ase"})", "json").model, Model::kBase);
  EXPECT_EQ(Config::parse(R"({"model": "b\u0061se", "swarm": {}})", "json").model, Model::kBase);
  EXPECT_MENTIONS(parse_error("{\n\"seed\": 01}", "json"), "line 2");
  EXPECT_MENTIONS(parse_error(R"({"seed": 3} x)", "json"), "after the closing");
  EXPECT_MENTIONS(parse_error(R"([1, 2])", "json"), "JSON object");
  EXPECT_MENTIONS(parse_error(R"({"model": "\ud800"})", "json"), "surrogate");
  EXPECT_MENTIONS(parse_error(R"({"seed": 1.})", "json"), "malformed number");
  EXPECT_MENTIONS(parse_error(R"({"seed": tru})", "json"), "unexpected character");
  EXPECT_MENTIONS(parse_error(R"({"swarm": {"rounds": "3"}})", "json"), "integer");
  EXPECT_MENTIONS(parse_error(R"({"motion": {"enabled": null}})", "json"), "true or false");
}

// Deep nesting is refused with a message, not a stack overflow.
TEST(ConfigText, DeepNestingIsRejected) {
  EXPECT_MENTIONS(parse_error("{\"a\": " + std::string(100000, '[') + "}", "json"),
                  "nested too deeply");
  std::string yaml;
  for (int depth = 0; depth < 40; ++depth) yaml += std::string(depth, ' ') + "k:\n";
  EXPECT_MENTIONS(parse_error(yaml + std::string(40, ' ') + "x: 1\n"), "nested too deeply");
}

TEST(ConfigText, UnknownFormatIsRejected) {
  EXPECT_MENTIONS(parse_error("seed: 3\n", "toml"), "unknown format");
}

TEST(ConfigRejects, UnknownTopLevelKey) {
  const std::string e = parse_error("colour_space: hsv\n");
  EXPECT_MENTIONS(e, "colour_space");
  EXPECT_MENTIONS(e, "unknown");
}

TEST(ConfigRejects, UnknownNestedKey) {
  const std::string e = parse_error("swarm:\n  rounds: 10\n  nope: 1\n");
  EXPECT_MENTIONS(e, "swarm.nope");
}

TEST(ConfigRejects, StringForAnInt) {
  const std::string e = parse_error("swarm:\n  rounds: many\n");
  EXPECT_MENTIONS(e, "swarm.rounds");
  EXPECT_MENTIONS(e, "integer");
}

TEST(ConfigRejects, RealForAnInt) {
  EXPECT_MENTIONS(parse_error("swarm:\n  rounds: 2.5\n"), "swarm.rounds");
}

TEST(ConfigRejects, MapForAFloat) {
  const std::string e = parse_error("field:\n  input_gain:\n    a: 1\n");
  EXPECT_MENTIONS(e, "field.input_gain");
  EXPECT_MENTIONS(e, "number");
}

TEST(ConfigRejects, StringForAFloat) {
  EXPECT_MENTIONS(parse_error("swarm:\n  lambda: small\n"), "swarm.lambda");
}

TEST(ConfigRejects, ScalarForAList) {
  EXPECT_MENTIONS(parse_error("conspicuity:\n  centre_levels: 2\n"), "conspicuity.centre_levels");
}

TEST(ConfigRejects, BadBoolean) {
  EXPECT_MENTIONS(parse_error("motion:\n  enabled: maybe\n"), "motion.enabled");
}

// YAML's .nan / .inf / -.inf are numbers, so they reach the finite check.
TEST(ConfigRejects, YamlNaN) {
  const std::string e = parse_error("field:\n  input_gain: .nan\n");
  EXPECT_MENTIONS(e, "field.input_gain");
  EXPECT_MENTIONS(e, "finite");
}

TEST(ConfigRejects, YamlInfinity) {
  const std::string pos = parse_error("swarm:\n  lambda: .inf\n");
  EXPECT_MENTIONS(pos, "swarm.lambda");
  EXPECT_MENTIONS(pos, "finite");
  const std::string neg = parse_error("field:\n  resting_level: -.inf\n");
  EXPECT_MENTIONS(neg, "field.resting_level");
  EXPECT_MENTIONS(neg, "finite");
}

TEST(ConfigRejects, NaNForAnInt) {
  EXPECT_MENTIONS(parse_error("swarm:\n  rounds: .nan\n"), "swarm.rounds");
}

TEST(ConfigRejects, NaNInJson) {
  // Bare NaN is not JSON; whatever the parser makes of it, it must be a ConfigError.
  parse_error(R"({"field": {"input_gain": NaN}})", "json");
}

TEST(ConfigRejects, OutOfRangeRounds) {
  const std::string e = parse_error("swarm:\n  rounds: 0\n");
  EXPECT_MENTIONS(e, "swarm.rounds");
  EXPECT_MENTIONS(e, "[1, 100000]");
}

TEST(ConfigRejects, OutOfRangeMapWidth) {
  const std::string e = parse_error("frame:\n  map_width: 5\n");
  EXPECT_MENTIONS(e, "frame.map_width");
  EXPECT_MENTIONS(e, "[16, 4096]");
}

TEST(ConfigRejects, OutOfRangeLambda) {
  const std::string e = parse_error("swarm:\n  lambda: 2\n");
  EXPECT_MENTIONS(e, "swarm.lambda");
  EXPECT_MENTIONS(e, "[0.0, 1.0]");
}

TEST(ConfigRejects, OutOfRangeListEntry) {
  const std::string e = parse_error("conspicuity:\n  surround_deltas: [2, 9]\n");
  EXPECT_MENTIONS(e, "conspicuity.surround_deltas");
  EXPECT_MENTIONS(e, "[1, 6]");
}

TEST(ConfigRejects, OutOfRangeValueSetInCode) {
  Config config;
  config.field.steps = 0;
  try {
    config.validate();
    ADD_FAILURE() << "validate accepted field.steps = 0";
  } catch (const ConfigError& e) {
    EXPECT_MENTIONS(e.what(), "field.steps");
  }
}

TEST(ConfigRejects, BadEnumValue) {
  const std::string e = parse_error("model: fancy\n");
  EXPECT_MENTIONS(e, "model");
  EXPECT_MENTIONS(e, "fancy");
  EXPECT_MENTIONS(e, "adaptive | base");
  EXPECT_MENTIONS(parse_error("appearance:\n  update: sideways\n"), "appearance.update");
}

TEST(ConfigRejects, MalformedYaml) {
  parse_error("swarm:\n  rounds: [1, 2\n");
  parse_error("swarm:\n  rounds: 3\n   x: : :\n");
}

// OpenCV's YAML reader, used before config_text.cpp, never returned on these (found by
// fuzz_config); they are rejected with the line that dedents.
TEST(ConfigRejects, LinesIndentedLessThanTheFirstKeyWithoutHanging) {
  const std::string e = parse_error("%YAML:1.0\n s: 0\n- x--\n\n");
  EXPECT_MENTIONS(e, "line 3: indented less than the first key (line 2)");
  EXPECT_MENTIONS(parse_error(" swarm:\n   rounds: 3\n-1--\n\n"), "line 3");
  EXPECT_EQ(Config::parse("   # comment\n\nswarm:\n  rounds: 7\n").swarm.rounds, 7);
}

TEST(ConfigRejects, MalformedJson) {
  parse_error(R"({"swarm": {"rounds": 3})", "json");
}

TEST(ConfigRejects, MapLargerThanProcessingFrame) {
  const std::string e =
      parse_error("frame:\n  processing_width: 100\n  processing_height: 80\n  map_width: 160\n");
  EXPECT_MENTIONS(e, "frame.map_width");
}

TEST(ConfigRejects, PyramidDeeperThanTheFrame) {
  EXPECT_MENTIONS(parse_error("conspicuity:\n  centre_levels: [8]\n  surround_deltas: [6]\n"),
                  "conspicuity.centre_levels");
}

TEST_F(ConfigFiles, WrongExtension) {
  const std::string path = write("run.txt", "seed: 3\n");
  const std::string e = load_error(path);
  EXPECT_MENTIONS(e, path);
  EXPECT_MENTIONS(e, ".yaml");
  EXPECT_MENTIONS(load_error(write("noextension", "seed: 3\n")), "noextension");
}

TEST_F(ConfigFiles, MissingFile) {
  const std::string path = (dir_ / "missing.yaml").string();
  const std::string e = load_error(path);
  EXPECT_MENTIONS(e, path);
  EXPECT_MENTIONS(e, "cannot be opened");
}

TEST_F(ConfigFiles, ErrorInAFileNamesTheFileAndTheKey) {
  const std::string path = write("bad.yaml", "swarm:\n  rounds: 0\n");
  const std::string e = load_error(path);
  EXPECT_MENTIONS(e, path);
  EXPECT_MENTIONS(e, "swarm.rounds");
  EXPECT_MENTIONS(e, "[1, 100000]");
}

TEST_F(ConfigFiles, MalformedYamlFile) {
  EXPECT_MENTIONS(load_error(write("broken.yaml", "swarm:\n  rounds: [1, 2\n")), "broken.yaml");
}

// A text value round-trips through the dump (quotes, backslashes, non-ASCII) and refuses control
// characters, which the dump could not write back.
TEST(Config, TextValuesRoundTripAndRefuseControlCharacters) {
  Config config;
  config.frame.ego_mask = "masks/\"hood\" \\ Kühler.png";
  EXPECT_EQ(Config::parse(config.dump()).frame.ego_mask, config.frame.ego_mask);
  config.frame.ego_mask = "hood\t.png";
  EXPECT_THROW(config.validate(), ConfigError);
  const std::string error = parse_error("frame:\n  ego_mask: \"hood\\n.png\"\n");
  EXPECT_NE(error.find("frame.ego_mask"), std::string::npos) << error;
  EXPECT_NE(error.find("control characters"), std::string::npos) << error;
}

// The presets in examples/configs are valid and each changes something.
TEST(Config, ExamplePresetsLoadAndDifferFromTheDefaults) {
  // Presets whose settings became the defaults, kept so that scripts naming them still work.
  const std::set<std::string> now_the_defaults = {"no-lawn.yaml"};
  int presets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(TRAILSWARM_SOURCE_DIR) / "examples/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++presets;
    Config preset;
    ASSERT_NO_THROW(preset = Config::load(entry.path().string())) << entry.path();
    if (now_the_defaults.count(entry.path().filename().string()))
      EXPECT_EQ(preset.dump(), Config{}.dump()) << entry.path();
    else
      EXPECT_NE(preset.dump(), Config{}.dump()) << entry.path();
  }
  EXPECT_GE(presets, 2);
}

}  // namespace
}  // namespace trailswarm
