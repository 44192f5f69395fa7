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

}  // namespace augment
