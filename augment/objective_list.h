// THE list of the objectives of Problem (1) that are functions of the transform (the robot term
// L_robot is the solver's IK, solver.h). One X(Name, member, label, default_weight, in_descent,
// point_arrows) per objective, in ObjectiveId order:
//   Name            the struct NameObjective (in augment/objectives/) and the id kNameObjective;
//   member          its ObjectiveSet member, and its key in scenes, runs, traces and figures;
//   label           its short name in legends, panel titles and tables;
//   default_weight  the paper's β (the target's is 1 and no scene key: it is not in the descent);
//   in_descent      part of the inner gradient descent (the target is approached by geodesic
//                   steps instead, solver.h);
//   point_arrows    its figures draw its per-point contributions; otherwise the rigid motion its
//                   6-D gradient asks of the rope.
// Everything that lists objectives expands this: the ids and names (objective_ids.h), the
// objective set and its evaluation (objectives.h), the weights' keys, the run and trace formats,
// the arrow groups and legends. docs/adding_an_objective.md says how to add one.
#pragma once

// A build with AUGSCOPE_TEST_OBJECTIVE (the sanitizer stage, scripts/test.sh) registers one more
// objective through this list: the weight-0 probe of objectives/probe.h, which changes no result
// and which tests/augment/objective_list_test.cpp finds in the trace, the legend and the gradient
// test.
#ifdef AUGSCOPE_TEST_OBJECTIVE
#define AUGMENT_TEST_OBJECTIVES(X) X(Probe, probe, "probe", 0.0, true, false)
#else
#define AUGMENT_TEST_OBJECTIVES(X)
#endif

// clang-format off
#define AUGMENT_OBJECTIVES(X)                                    \
  X(Target,           target,             "target",         1.0,  false, false)  \
  X(Bbox,             bbox,               "bbox",           0.05, true,  true)   \
  X(Valid,            valid,              "valid",          1.0,  true,  false)  \
  X(Occupancy,        occupancy,          "occupancy",      1.0,  true,  true)   \
  X(DeltaMinDistance, delta_min_distance, "delta min dist", 0.1,  true,  true)   \
  AUGMENT_TEST_OBJECTIVES(X)
// clang-format on
