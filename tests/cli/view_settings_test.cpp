// viewSettingsJson must name every option addViewOptions registers that changes what is drawn:
// shard manifests compare it, and an option missing there would let shards drawn with different
// views merge. For each option (but the run source's), some value must change the JSON.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "cli/view_cli.h"

namespace {

// The settings after parsing "run.json ARGS", or nothing if CLI11 refuses the arguments.
std::optional<nlohmann::json> settingsFor(const std::string& args) {
  CLI::App cli("view options");
  viz::ViewSettings o;
  cli::addViewOptions(cli, o);
  try {
    cli.parse("run.json " + args, false);
  } catch (const CLI::ParseError&) {
    return std::nullopt;
  }
  return viz::viewSettingsJson(o);
}

TEST(ViewSettings, EveryDrawingOptionChangesTheSettings) {
  const std::optional<nlohmann::json> defaults = settingsFor("");
  ASSERT_TRUE(defaults.has_value());
  CLI::App cli("view options");
  viz::ViewSettings o;
  cli::addViewOptions(cli, o);
  // The run source: --scene and --example are recorded by the callers, --cache draws nothing.
  const std::vector<std::string> source = {"run", "--scene", "--example", "--cache", "--help"};
  int checked = 0;
  for (const CLI::Option* option : cli.get_options()) {
    const std::string name = option->get_name();
    if (std::find(source.begin(), source.end(), name) != source.end()) continue;
    bool changes = false;
    for (const std::string value : {"", "2", "0.5", "10x20", "none", "y=0.7", "overview"}) {
      const std::optional<nlohmann::json> s = settingsFor(name + " " + value);
      if (s && *s != *defaults) {
        changes = true;
        break;
      }
    }
    EXPECT_TRUE(changes) << name << " is not in viewSettingsJson";
    ++checked;
  }
  EXPECT_GE(checked, 19);
}

}  // namespace
