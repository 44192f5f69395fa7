// The learning-benefit experiment (`augscope benefit`, docs/benefit.md): the paper's downstream
// test in miniature. A classifier of the approximate model's accuracy (is_close, from
// augment/transition_generator.h) is trained on N original transitions, alone ("none") or with up
// to K augmentations of each (Gaussian noise, the paper's solver, the contact solver), and scored
// on a held-out test set of transitions from start states never used for training.
//
// - Data: a pool of originals and a test set, drawn once per run seed (transition_generator.h).
//   Experiment seed s picks its originals as the first N of a seeded permutation of the pool, so
//   the sets of the Ns are nested. An original's augmentations are a function of the run seed
//   and the original (augment/seeds.h: the name "pool_0042"), whatever seed picked it.
// - Augmentations keep their original's label, as in the paper. The optimizing methods train on
//   their accepted augmentations only (what a user of augscope would train on); the Gaussian
//   baseline on all its draws, as the paper's noise baseline had no validity check.
// - Validity of kept labels: the first `agreement` training augmentations of every original are
//   simulated by both models; the share whose true is_close equals the kept label is reported.
// - Classifier: pipeline/mlp_classifier.h on pipeline/transition_features.h; for a given (s, N)
//   every method starts from the same initial weights (common random numbers).
// - Metrics (classifier_metrics.h) per (method, N): mean and 95% t-interval over seeds, and the
//   paired difference to "none" with its interval.
// Work runs on `threads` threads in fixed slots, so the numbers do not depend on the thread count.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "augment/evaluation.h"
#include "augment/transition_generator.h"
#include "pipeline/classifier_metrics.h"
#include "pipeline/mlp_classifier.h"

namespace pipeline {

// The methods benefit knows, in table order.
const std::vector<std::string>& benefitMethods();

struct BenefitOptions {
  std::filesystem::path scene;
  std::vector<int> originals{25, 50, 100, 200};
  int augmentations = 25;
  std::vector<std::string> methods{"none", "gaussian", "paper", "contact"};
  int seeds = 10;
  int test = 1000;
  int pool = 0;       // transitions to pick originals from; 0: twice the largest N
  int agreement = 2;  // training augmentations per original re-labelled by the simulator
  std::uint64_t seed = 0;
  int threads = 0;    // 0: all cores
  std::string cache;  // SDF cache folder; empty: the default
  augment::TransitionSettings transitions;
  MlpSettings mlp;
};

// Throws core::InputError for an unknown or repeated method, an N < 1, K < 0, fewer than 1 seed,
// a test set under 20, or a pool smaller than the largest N.
void validateBenefitOptions(const BenefitOptions& options);

struct BenefitCell {
  std::string method;
  int originals = 0;
  double training_examples = 0;  // mean over seeds
  augment::Interval accuracy, balanced_accuracy, auc;
  augment::Interval balanced_gain, auc_gain;  // paired, minus "none" (zero for "none")
  std::vector<BinaryMetrics> per_seed;
};

struct MethodSummary {
  std::string method;
  long attempted = 0, accepted = 0, used = 0;  // augmentations of the originals the seeds use
  long checked = 0, agreed = 0;                // kept labels re-simulated, and those that held
  double seconds = 0;  // seconds its augmentation tasks took, summed over the workers
};

struct BenefitResult {
  BenefitOptions options;
  std::string scene_name;
  int pool = 0, test = 0;
  double pool_close_share = 0, test_close_share = 0;
  long failed_draws = 0;  // transitions no sub-draw produced (skipped)
  std::vector<MethodSummary> methods;
  std::vector<BenefitCell> cells;  // method-major, then N
  double seconds_data = 0, seconds_augment = 0, seconds_train = 0;
};

BenefitResult runBenefit(const BenefitOptions& options);

nlohmann::ordered_json benefitJson(const BenefitResult& result);
// One row per (method, N): the metrics' means and interval bounds, the gains, the agreement.
std::string benefitCsv(const BenefitResult& result);
// A Markdown table of the cells (balanced accuracy and AUC with intervals) and the agreement.
std::string benefitTable(const BenefitResult& result);

}  // namespace pipeline
