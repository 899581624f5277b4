// config/reader.cpp: MapReader, the typed access to one YAML map of a deck. Unknown keys are
// refused with a "did you mean", wrong types and out-of-range values name the file, line,
// column and dotted key, and every value read (given or defaulted) is recorded in the resolved
// tree that the run log shows.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "peridot/config/reader.hpp"

using namespace peridot;
using config::MapReader;

namespace {

const std::string kFile = "deck.yaml";

// The reader of the document's map `steel`, as the deck reader would make it for
// materials.steel, recording into `out`.
MapReader reader(const YAML::Node& doc, YAML::Node out, std::vector<std::string> allowed,
                 const MapReader::Explain& explain = {}) {
  return MapReader(doc["steel"], "materials.steel", &kFile, out, std::move(allowed), explain);
}

// The message of the InputError that f throws (a test failure when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool same(Vec3 a, Vec3 b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

}  // namespace

TEST(ConfigReader, UnknownKeyNamesTheKeyAndSuggestsTheClosest) {
  const YAML::Node doc = YAML::Load("steel:\n  densty: 7800\n  name: s\n");
  const std::string e = error_of([&] { reader(doc, YAML::Node(), {"density", "name"}); });
  EXPECT_EQ(e,
            "deck.yaml:2:3: error: 'materials.steel.densty': unknown key (did you mean "
            "'density'?); expected one of: density, name");
}

TEST(ConfigReader, UnknownKeyFarFromEveryCandidateListsThemWithoutASuggestion) {
  const YAML::Node doc = YAML::Load("steel:\n  colour: red\n");
  const std::string e = error_of([&] { reader(doc, YAML::Node(), {"density", "name"}); });
  EXPECT_EQ(e,
            "deck.yaml:2:3: error: 'materials.steel.colour': unknown key; expected one of: "
            "density, name");
}

TEST(ConfigReader, AnExplanationReplacesTheUnknownKeyMessage) {
  const YAML::Node doc = YAML::Load("steel:\n  horizon_factor: 3\n");
  const MapReader::Explain explain = [](const std::string& key) -> std::optional<std::string> {
    if (key == "horizon_factor") return "belongs in discretization";
    return std::nullopt;
  };
  const std::string e = error_of([&] { reader(doc, YAML::Node(), {"density"}, explain); });
  EXPECT_EQ(e, "deck.yaml:2:3: error: 'materials.steel.horizon_factor': belongs in discretization");
}

TEST(ConfigReader, ClosestMatchTakesOnlyNearCandidates) {
  const std::vector<std::string> keys = {"horizon", "spacing", "dimension"};
  EXPECT_EQ(config::closest_match("horizn", keys), "horizon");
  EXPECT_EQ(config::closest_match("spcing", keys), "spacing");
  EXPECT_EQ(config::closest_match("xyz", keys), "");
  EXPECT_EQ(config::did_you_mean("dimensoin", keys), " (did you mean 'dimension'?)");
  EXPECT_EQ(config::did_you_mean("colour", keys), "");
}

TEST(ConfigReader, WrongTypesNameTheValueAndItsLocation) {
  const YAML::Node doc = YAML::Load(
      "steel:\n"
      "  density: heavy\n"
      "  steps: 1.5\n"
      "  name: [a, b]\n"
      "  centre: [1, 2]\n"
      "  rate: .inf\n"
      "  point: [1, x, 3]\n");
  const std::vector<std::string> keys = {"density", "steps", "name", "centre", "rate", "point"};
  const MapReader r = reader(doc, YAML::Node(YAML::NodeType::Map), keys);
  EXPECT_EQ(error_of([&] { r.number("density"); }),
            "deck.yaml:2:12: error: 'materials.steel.density': expected a number, got 'heavy'");
  EXPECT_EQ(error_of([&] { r.integer("steps", 1, 1); }),
            "deck.yaml:3:10: error: 'materials.steel.steps': expected an integer, got '1.5'");
  EXPECT_EQ(error_of([&] { r.string("name"); }),
            "deck.yaml:4:9: error: 'materials.steel.name': expected a string, got a list");
  EXPECT_EQ(error_of([&] { r.vec3("centre"); }),
            "deck.yaml:5:11: error: 'materials.steel.centre': expected a list of 3 numbers, got 2 "
            "numbers");
  EXPECT_TRUE(same(r.vec3("centre", 2), Vec3{1, 2, 0}));  // in 2D, z defaults to 0
  EXPECT_EQ(error_of([&] { r.number("rate"); }),
            "deck.yaml:6:9: error: 'materials.steel.rate': expected a number, got '.inf'");
  // An element of a list: its own column.
  EXPECT_EQ(error_of([&] { r.vec3("point"); }),
            "deck.yaml:7:14: error: 'materials.steel.point': expected a number, got 'x'");
  EXPECT_EQ(error_of([&] { r.map("density", {}); }),
            "deck.yaml:2:12: error: 'materials.steel.density': expected a map of keys, got "
            "'heavy'");
}

TEST(ConfigReader, OutOfRangeAndMissingValuesAreRefused) {
  const YAML::Node doc = YAML::Load("steel:\n  density: -1\n  steps: 0\n  horizon: 0\n");
  const MapReader r =
      reader(doc, YAML::Node(YAML::NodeType::Map), {"density", "steps", "horizon", "name"});
  EXPECT_EQ(error_of([&] { r.positive("density"); }),
            "deck.yaml:2:12: error: 'materials.steel.density': expected a positive number, got -1");
  EXPECT_EQ(error_of([&] { r.positive("horizon", 1.0); }),
            "deck.yaml:4:12: error: 'materials.steel.horizon': expected a positive number, got 0");
  EXPECT_EQ(error_of([&] { r.integer("steps", 10, 1); }),
            "deck.yaml:3:10: error: 'materials.steel.steps': expected an integer >= 1, got 0");
  EXPECT_EQ(r.integer("steps", 10, 0), 0);
  // A missing key is located at the map that lacks it.
  EXPECT_EQ(error_of([&] { r.string("name"); }),
            "deck.yaml:2:3: error: 'materials.steel.name': required key is missing (expected a "
            "string)");
  EXPECT_EQ(error_of([&] { r.number("name"); }),
            "deck.yaml:2:3: error: 'materials.steel.name': required key is missing (expected a "
            "number)");
}

TEST(ConfigReader, TheResolvedTreeRecordsWhatWasReadGivenOrDefaulted) {
  const YAML::Node doc = YAML::Load(
      "steel:\n"
      "  density: 7800\n"
      "  centre: [1, 2, 3]\n"
      "  failure: {stretch: 0.01}\n"
      "  unread: 5\n");
  YAML::Node out(YAML::NodeType::Map);
  const MapReader r = reader(doc, out, {"density", "centre", "failure", "steps", "name", "unread"});
  EXPECT_EQ(r.number("density"), 7800);
  EXPECT_TRUE(same(r.vec3("centre"), Vec3{1, 2, 3}));
  EXPECT_EQ(r.integer("steps", 10, 1), 10);
  EXPECT_EQ(r.string("name", "mild"), "mild");
  EXPECT_EQ(r.optional_number("thickness"), std::nullopt);
  const MapReader failure = r.map("failure", {"stretch"});
  EXPECT_EQ(failure.path(), "materials.steel.failure");
  EXPECT_EQ(failure.key_path("stretch"), "materials.steel.failure.stretch");
  EXPECT_EQ(failure.positive("stretch"), 0.01);

  EXPECT_EQ(out["density"].as<double>(), 7800);
  EXPECT_EQ(out["steps"].as<long>(), 10);  // the default, filled in
  EXPECT_EQ(out["name"].as<std::string>(), "mild");
  ASSERT_TRUE(out["centre"].IsSequence());
  EXPECT_EQ(out["centre"].size(), 3u);
  EXPECT_EQ(out["centre"].Style(), YAML::EmitterStyle::Flow);
  EXPECT_EQ(out["failure"]["stretch"].as<double>(), 0.01);
  // What was given but never read, and what was asked for but absent with no default, are not
  // in the resolved deck.
  EXPECT_FALSE(out["unread"].IsDefined());
  EXPECT_FALSE(out["thickness"].IsDefined());
  // Its text, as the run log shows it.
  YAML::Emitter text;
  text << out;
  EXPECT_EQ(std::string(text.c_str()),
            "density: 7800\ncentre: [1, 2, 3]\nsteps: 10\nname: mild\nfailure:\n  stretch: 0.01");
}

TEST(ConfigReader, LocationsPointAtTheValueOrElseTheMap) {
  const YAML::Node doc = YAML::Load("steel:\n  density: 7800\n");
  const MapReader r = reader(doc, YAML::Node(YAML::NodeType::Map), {"density", "name"});
  EXPECT_TRUE(r.has("density"));
  EXPECT_FALSE(r.has("name"));
  const SourceLoc at = r.loc("density");
  EXPECT_EQ(at.file, kFile);
  EXPECT_EQ(at.line, 2);
  EXPECT_EQ(at.column, 12);
  EXPECT_EQ(at.key, "materials.steel.density");
  const SourceLoc missing = r.loc("name");
  EXPECT_EQ(missing.line, 2);
  EXPECT_EQ(missing.column, 3);
  EXPECT_EQ(missing.key, "materials.steel.name");
  EXPECT_EQ(error_of([&] { r.fail("density", "too dense"); }),
            "deck.yaml:2:12: error: 'materials.steel.density': too dense");
}
