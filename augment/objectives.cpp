#include "augment/objectives.h"

#include "augment/input_error.h"
#include "augment/valid_model.h"

namespace augment {

ObjectiveSet makeObjectives(const Scene& scene, const SignedDistanceField& sdf,
                            const MovedPoints& moved) {
  if (!scene.valid.model.empty() && !scene.valid.learned) {
    throw InputError(scene.file, "valid.model is set (" + scene.valid.model.string() +
                                     ") but was not loaded (use loadScene or setValidModel)");
  }
  ObjectiveSet set;
  set.bbox = BboxObjective(scene.workspace);
  set.valid = scene.valid.learned ? ValidObjective(scene.valid.learned, scene.valid.threshold)
                                  : ValidObjective(scene.valid.max_tilt);
  set.occupancy = OccupancyObjective(sdf, moved, scene.rope.radius + scene.occupancy.contact_margin,
                                     scene.occupancy.penetration_tolerance);
  set.delta_min_distance = DeltaMinDistanceObjective(sdf, moved);
  set.weights = scene.weights;
  return set;
}

void evaluateObjectives(const ObjectiveSet& objectives, const TransformedPoints& q,
                        bool with_contributions, Evaluation* out) {
  out->descent_gradient.setZero();
  out->descent_cost = 0;
  out->contributions.clear();
  std::vector<PointContribution>* contributions =
      with_contributions ? &out->contributions : nullptr;
  objectives.forEach([&](ObjectiveId id, const auto& objective, double weight, bool in_descent) {
    ObjectiveValue& v = out->values[id];
    objective.evaluate(q, &v.cost, &v.gradient, contributions);
    v.weighted = weight * v.cost;
    if (in_descent) {
      out->descent_gradient += weight * v.gradient;
      out->descent_cost += v.weighted;
    }
  });
}

}  // namespace augment
