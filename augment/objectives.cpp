#include "augment/objectives.h"

#include "augment/valid_model.h"
#include "core/input_error.h"

namespace augment {

ObjectiveSet makeObjectives(const Scene& scene, const SignedDistanceField& sdf,
                            const MovedPoints& moved) {
  if (!scene.valid.model.empty() && !scene.valid.learned) {
    throw core::InputError(scene.file, "valid.model is set (" + scene.valid.model.string() +
                                           ") but was not loaded (use loadScene or setValidModel)");
  }
  const ObjectiveInputs inputs{scene, sdf, moved};
  ObjectiveSet set;
#define AUGMENT_OBJECTIVE_MAKE(Name, member, label, weight, in_descent, point_arrows) \
  set.member = Name##Objective::make(inputs);
  AUGMENT_OBJECTIVES(AUGMENT_OBJECTIVE_MAKE)
#undef AUGMENT_OBJECTIVE_MAKE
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
