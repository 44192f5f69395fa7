#include "augment/trace.h"

#include <array>
#include <utility>

namespace augment {

namespace {
constexpr std::array<std::pair<TracePhase, std::string_view>, 4> kPhaseNames = {{
    {TracePhase::kTarget, "target"},
    {TracePhase::kDescent, "descent"},
    {TracePhase::kIk, "ik"},
    {TracePhase::kCheck, "check"},
}};
}  // namespace

std::string_view tracePhaseName(TracePhase phase) {
  for (const auto& [p, name] : kPhaseNames) {
    if (p == phase) return name;
  }
  return "unknown";
}

std::optional<TracePhase> tracePhaseFromName(std::string_view name) {
  for (const auto& [p, n] : kPhaseNames) {
    if (n == name) return p;
  }
  return std::nullopt;
}

TraceStep traceStep(int iteration, int outer, int inner, TracePhase phase, const RigidTransform& X,
                    const Evaluation& eval, double step_size) {
  TraceStep step;
  step.iteration = iteration;
  step.outer = outer;
  step.inner = inner;
  step.phase = phase;
  step.X = X;
  step.objectives = eval.values;
  step.contributions = eval.contributions;
  step.step_size = step_size;
  return step;
}

}  // namespace augment
