// The settings field tables (augment/scene_fields.h) drive the scene reader, the run writer and
// reader and docs/settings.md: the reference equals the tables, every table key is read from a
// scene and survives a run's round trip, and an unknown key is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "augment/augmentation_io.h"
#include "augment/json_reader.h"
#include "augment/scene.h"
#include "augment/scene_fields.h"
#include "common/run_command.h"
#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using testing_common::slurp;
using testing_common::sourceDir;

TEST(SettingsReference, DocsSettingsMdIsTheFieldTables) {
  const fs::path doc = sourceDir() / "docs/settings.md";
  std::string expected = augment::settingsReferenceMarkdown();
#ifdef AUGSCOPE_TEST_OBJECTIVE
  // The probe's weight (augment/objective_list.h) is the one row the shipped reference lacks.
  const size_t probe_row = expected.find("| `weights.probe` | ");
  ASSERT_NE(probe_row, std::string::npos) << "the test objective's weight is not documented";
  expected.erase(probe_row, expected.find('\n', probe_row) + 1 - probe_row);
#endif
  if (std::getenv("AUGSCOPE_UPDATE_DOCS")) std::ofstream(doc, std::ios::binary) << expected;
  ASSERT_TRUE(fs::exists(doc)) << doc << " is missing: run with AUGSCOPE_UPDATE_DOCS=1";
  EXPECT_EQ(slurp(doc), expected) << "docs/settings.md differs from the field tables: run "
                                     "this test with AUGSCOPE_UPDATE_DOCS=1";
}

// Every table key with a value other than its default, in a scene file; the loaded scene and a
// run's settings written and read back carry those values.
// GCC 12 sees the Vector3d branch, instantiated for every struct, read past a struct that has no
// Vector3d member (RobotSettings) and warns; that branch never runs for such a struct.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
template <class S>
void setEveryField(nlohmann::json& section, std::span<const augment::Field<S>> fields, int* count) {
  static const S defaults{};
  for (const augment::Field<S>& f : fields) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(defaults.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            section[f.name] = defaults.*member * 0.9 + 0.0001;  // within every range checked
          } else if constexpr (std::is_same_v<T, int>) {
            section[f.name] = defaults.*member + 1;
          } else {
            const Eigen::Vector3d v = defaults.*member * 1.1;
            section[f.name] = nlohmann::json::array({v.x(), v.y(), v.z()});
          }
        },
        f.member);
    ++*count;
  }
}
#pragma GCC diagnostic pop

template <class S>
void expectEveryField(const S& got, const nlohmann::json& section,
                      std::span<const augment::Field<S>> fields, const std::string& where) {
  const nlohmann::json written = augment::fieldsJson(got, fields);
  for (const augment::Field<S>& f : fields) {
    EXPECT_EQ(written.at(f.name), section.at(f.name)) << where << " " << f.name;
  }
}

TEST(SettingsReference, EveryTableKeyIsReadFromTheSceneAndKeptByARun) {
  const fs::path bundled = sourceDir() / "scenes/engine_bay.json";
  nlohmann::json j = nlohmann::json::parse(slurp(bundled));
  int count = 0;
  setEveryField(j["solver"], augment::solverFields(), &count);
  setEveryField(j["occupancy"], augment::occupancyFields(), &count);
  setEveryField(j["acceptance"], augment::acceptanceFields(), &count);
  setEveryField(j["transform_bounds"], augment::transformBoundsFields(), &count);
  setEveryField(j["rope"], augment::ropeFields(), &count);
  setEveryField(j["robot"], augment::robotFields(), &count);
  setEveryField(j["valid"], augment::validFields(), &count);
  // The rope's point count must stay what the grippers' indices and the recordings need.
  j["rope"]["points"] = 25;
  j["robot"]["ik_attempts"] = 3;
  EXPECT_EQ(count, 11 + 3 + 6 + 4 + 3 + 2 + 2);
  // Absolute paths: the copy lives elsewhere.
  const fs::path dir = fs::temp_directory_path() / "augscope_settings_reference";
  fs::create_directories(dir);
  const fs::path bay = bundled.parent_path();
  for (nlohmann::json& e : j["environment"])
    e["mesh"] = (bay / e["mesh"].get<std::string>()).string();
  j["robot"]["urdf"] = (bay / j["robot"]["urdf"].get<std::string>()).string();
  j.erase("examples");
  if (j.contains("valid") && j["valid"].contains("model")) {
    j["valid"]["model"] = (bay / j["valid"]["model"].get<std::string>()).string();
  }
  std::ofstream(dir / "scene.json") << j.dump(2);
  const augment::Scene scene = augment::loadScene(dir / "scene.json");
  expectEveryField(scene.solver, j["solver"], augment::solverFields(), "scene");
  expectEveryField(scene.occupancy, j["occupancy"], augment::occupancyFields(), "scene");
  expectEveryField(scene.acceptance, j["acceptance"], augment::acceptanceFields(), "scene");
  expectEveryField(scene.transform_bounds, j["transform_bounds"], augment::transformBoundsFields(),
                   "scene");
  expectEveryField(scene.rope, j["rope"], augment::ropeFields(), "scene");
  expectEveryField(static_cast<const augment::RobotSettings&>(scene.robot), j["robot"],
                   augment::robotFields(), "scene");
  expectEveryField(scene.valid, j["valid"], augment::validFields(), "scene");

  // A run's header written and read back.
  augment::AugmentationRun run;
  run.settings = augment::runSettings(scene, augment::AugmentSettings{});
  run.example_name = "x";
  run.layout.states = 1;
  run.layout.rope_points = 25;
  const nlohmann::json written = augment::augmentationsToJson(run, dir);
  const augment::AugmentationRun back = augment::augmentationsFromJson(written, dir / "a.json");
  expectEveryField(back.settings.solver, j["solver"], augment::solverFields(), "run");
  expectEveryField(back.settings.occupancy, j["occupancy"], augment::occupancyFields(), "run");
  expectEveryField(back.settings.acceptance, j["acceptance"], augment::acceptanceFields(), "run");
  expectEveryField(back.settings.transform_bounds, j["transform_bounds"],
                   augment::transformBoundsFields(), "run");
  expectEveryField(back.settings.robot, j["robot"], augment::robotFields(), "run");
  expectEveryField(back.settings.valid, j["valid"], augment::validFields(), "run");
  EXPECT_EQ(back.settings.valid.model, scene.valid.model);
  EXPECT_EQ(back.settings.weights, scene.weights);
  fs::remove_all(dir);
}

TEST(SettingsReference, AnUnknownKeyNamesTheKnownOnes) {
  const nlohmann::json j = {{"outer_steps", 2}, {"outer_stps", 3}};
  const fs::path file = "scene.json";
  const augment::JsonReader reader(j, file, "solver");
  augment::SolverSettings s;
  try {
    augment::readFields(reader, s, augment::solverFields(), {"kind"});
    FAIL() << "outer_stps was accepted";
  } catch (const core::InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("solver.outer_stps is an unknown key"), std::string::npos) << message;
    EXPECT_NE(message.find("kind, outer_steps, inner_steps"), std::string::npos) << message;
  }
}

}  // namespace
