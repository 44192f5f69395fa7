// The figures' side of the objective list (augment/objective_list.h): every objective listed there
// is an arrow group with a name, a label, a colour of its own and a legend entry, is drawn as point
// or rigid arrows as the list says, can be chosen with --objectives, and has a column in the
// augment command's table. In a build with AUGSCOPE_TEST_OBJECTIVE this covers the probe, which is
// registered by the list alone (tests/augment/objective_list_test.cpp checks the method's side).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "augment/augmentation_io.h"
#include "pipeline/augment_pipeline.h"
#include "viz/contribution_arrows.h"
#include "viz/group_legend.h"
#include "viz/view_settings.h"

namespace viz {
namespace {

std::vector<ArrowGroup> allGroups() {
  return parseGroups("all");
}

TEST(ObjectiveGroups, AreTheListsObjectivesThenRobotAndTotal) {
  std::vector<std::string> expected(augment::kObjectiveNames.begin(),
                                    augment::kObjectiveNames.end());
  expected.push_back("robot");
  expected.push_back("total");
  ASSERT_EQ(allGroups().size(), expected.size());
  for (size_t g = 0; g < expected.size(); ++g) {
    const ArrowGroup group = static_cast<ArrowGroup>(g);
    EXPECT_EQ(arrowGroupName(group), expected[g]);
    EXPECT_EQ(arrowGroupFromName(expected[g]), group);
    EXPECT_EQ(parseGroups(expected[g]), std::vector<ArrowGroup>{group});
  }
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    EXPECT_EQ(arrowGroupLabel(static_cast<ArrowGroup>(id)), augment::kObjectiveLabels[id]);
  }
}

TEST(ObjectiveGroups, EachHasItsOwnColourAndALegendEntry) {
  std::set<std::tuple<float, float, float>> colours;
  for (const ArrowGroup g : allGroups()) {
    const Eigen::Vector3f c = arrowGroupColor(g);
    colours.insert({c.x(), c.y(), c.z()});
  }
  EXPECT_EQ(colours.size(), allGroups().size());

  const std::vector<render::LegendEntry> legend = groupLegend(allGroups());
  // Occupancy has one entry per kind of contribution (attract, repel, penetration).
  EXPECT_EQ(legend.size(), allGroups().size() + 2);
  for (const ArrowGroup g : allGroups()) {
    if (g == ArrowGroup::kOccupancy) continue;
    int found = 0;
    for (const render::LegendEntry& e : legend) {
      found += e.label == arrowGroupLabel(g) && e.color == arrowGroupColor(g);
    }
    EXPECT_EQ(found, 1) << arrowGroupName(g);
  }
}

TEST(ObjectiveGroups, PointAndRigidArrowsAsTheListSays) {
  std::vector<ArrowGroup> rigid;
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    const ArrowGroup g = static_cast<ArrowGroup>(id);
    EXPECT_EQ(isPointGroup(g), augment::kObjectivePointArrows[id]) << arrowGroupName(g);
    if (!augment::kObjectivePointArrows[id]) rigid.push_back(g);
  }
  EXPECT_TRUE(isPointGroup(ArrowGroup::kRobot));
  EXPECT_FALSE(isPointGroup(ArrowGroup::kTotal));
  rigid.push_back(ArrowGroup::kTotal);
  EXPECT_EQ(rigidGroups(), rigid);
  // The paper's rigid groups are target and valid; a test build adds the probe.
  EXPECT_GE(rigid.size(), 3u);
  EXPECT_EQ(rigid.front(), ArrowGroup::kTarget);
}

TEST(ObjectiveGroups, RigidGradientsFollowTheWeights) {
  augment::TraceStep step;
  augment::ObjectiveWeights weights = augment::kDefaultWeights;
  augment::Vector6d total = augment::Vector6d::Zero();
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    step.objectives[id].gradient = augment::Vector6d::Constant(id + 1.0);
    weights[id] = 0.5 + id;
    if (augment::kObjectiveInDescent[id]) total += weights[id] * step.objectives[id].gradient;
  }
  EXPECT_EQ(rigidGradient(step, ArrowGroup::kTotal, weights), total);
  for (const ArrowGroup g : rigidGroups()) {
    if (g == ArrowGroup::kTotal) continue;
    const int id = static_cast<int>(g);
    EXPECT_EQ(rigidGradient(step, g, weights), weights[id] * step.objectives[id].gradient);
  }
  EXPECT_EQ(rigidGradient(step, ArrowGroup::kOccupancy, weights), augment::Vector6d::Zero());
}

TEST(ObjectiveGroups, TheAugmentTableHasAColumnPerObjective) {
  augment::AugmentationRun run;
  run.example_name = "e";
  augment::AugmentationResult r;
  for (int id = 0; id < augment::kObjectiveCount; ++id) r.final_costs[id].weighted = id + 1.0;
  run.augmentations.push_back(r);
  const std::string table = pipeline::summaryTable(run);
  const size_t header_start = table.find('\n') + 1;
  const std::string header =
      table.substr(header_start, table.find('\n', header_start) - header_start);
  size_t at = 0;
  for (const std::string_view label : augment::kObjectiveLabels) {
    const size_t found = header.find(std::string(label), at);
    ASSERT_NE(found, std::string::npos) << label << " in " << header;
    at = found + label.size();
  }
  // Each objective's cost sits in its column: 1.00e+00, 2.00e+00, ... in list order.
  size_t value_at = 0;
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    char number[16];
    std::snprintf(number, sizeof number, "%.2e", id + 1.0);
    const size_t found = table.find(number, value_at);
    ASSERT_NE(found, std::string::npos) << number;
    value_at = found + 1;
  }
}

}  // namespace
}  // namespace viz
