#include "pipeline/benefit.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "augment/seeds.h"
#include "augment/text_format.h"
#include "core/input_error.h"
#include "pipeline/augment_pipeline.h"
#include "pipeline/parallel_for.h"
#include "pipeline/progress.h"
#include "pipeline/transition_features.h"

namespace pipeline {
namespace {

using augment::Example;
using augment::format;

// A set of transitions drawn from `tag` seeds, in index order (failed draws left out).
struct DrawnSet {
  std::vector<Example> examples;
  long failed = 0;
};

DrawnSet drawTransitions(const augment::TransitionContext& context,
                         const augment::TransitionSettings& settings, std::uint64_t seed,
                         const std::string& tag, int count, int threads) {
  std::vector<std::optional<augment::Transition>> slots(static_cast<size_t>(count));
  parallelFor(
      count, threads,
      [&](int i) {
        char name[32];
        std::snprintf(name, sizeof name, "%s_%04d", tag.c_str(), i);
        slots[size_t(i)] = augment::drawTransition(
            context, settings, augment::augmentationSeed(seed, "benefit-" + tag, i, 0), name);
      },
      progressBar(tag + " transitions"));
  DrawnSet set;
  for (auto& slot : slots) {
    if (slot)
      set.examples.push_back(std::move(slot->example));
    else
      ++set.failed;
  }
  return set;
}

int closeLabel(const Example& e) {
  return e.label.at("is_close").get<bool>() ? 1 : 0;
}

double closeShare(const std::vector<Example>& examples) {
  double close = 0;
  for (const Example& e : examples) close += closeLabel(e);
  return examples.empty() ? 0.0 : close / double(examples.size());
}

augment::AugmentSettings methodSettings(const std::string& method, const BenefitOptions& o) {
  augment::AugmentSettings s;
  s.count = o.augmentations;
  s.seed = o.seed;
  s.trace = false;
  s.resimulate = true;
  if (method == "gaussian") {
    s.method = augment::Method::kGaussian;
  } else {
    s.method = augment::Method::kOptimize;
    s.solver = method == "paper" ? augment::SolverKind::kPaper : augment::SolverKind::kContact;
  }
  return s;
}

// The training augmentations of one original under one method, as feature rows, with the
// agreement check of the first `agreement` of them.
struct AugmentedOriginal {
  std::vector<Eigen::VectorXf> rows;
  long attempted = 0, accepted = 0, checked = 0, agreed = 0;
  double seconds = 0;
};

AugmentedOriginal augmentOriginal(const SceneResources& resources, const Example& original,
                                  const std::string& method, const BenefitOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  AugmentedOriginal out;
  const augment::AugmentSettings settings = methodSettings(method, o);
  const augment::AugmentationProblem problem = makeProblem(resources, original, settings);
  const int label = closeLabel(original);
  const augment::RopeSimSettings sim = augment::ropeSimSettings(resources.scene);
  const std::array<int, 2> held = augment::heldIndices(resources.scene);
  for (const augment::AugmentationResult& r : augment::augmentExample(problem, settings)) {
    ++out.attempted;
    out.accepted += r.accepted();
    if (!r.accepted() && method != "gaussian") continue;
    out.rows.push_back(transitionFeatures(r.augmented, resources.sdf));
    if (out.checked < o.agreement) {
      const augment::LabelledNext next = augment::labelTransition(
          resources.sdf, sim, r.augmented.states[0], r.augmented.actions[0], held);
      ++out.checked;
      out.agreed += int(next.is_close) == label;
    }
  }
  out.seconds = secondsSince(start);
  return out;
}

augment::Interval pairedGain(const std::vector<BinaryMetrics>& m,
                             const std::vector<BinaryMetrics>& none,
                             double BinaryMetrics::*metric) {
  std::vector<double> d;
  for (size_t s = 0; s < m.size(); ++s) d.push_back(m[s].*metric - none[s].*metric);
  return meanInterval(d);
}

Eigen::MatrixXf stack(const std::vector<const Eigen::VectorXf*>& rows, int columns) {
  Eigen::MatrixXf m(Eigen::Index(rows.size()), columns);
  for (size_t i = 0; i < rows.size(); ++i) m.row(Eigen::Index(i)) = rows[i]->transpose();
  return m;
}

std::string intervalText(const augment::Interval& i) {
  return format("%.3f", i.value) + " [" + format("%.3f", i.lo) + ", " + format("%.3f", i.hi) + "]";
}

nlohmann::ordered_json intervalJson(const augment::Interval& i) {
  return {{"mean", i.value}, {"lo", i.lo}, {"hi", i.hi}, {"n", i.n}};
}

}  // namespace

const std::vector<std::string>& benefitMethods() {
  static const std::vector<std::string> methods{"none", "gaussian", "paper", "contact"};
  return methods;
}

void validateBenefitOptions(const BenefitOptions& o) {
  std::set<std::string> seen;
  if (o.methods.empty()) throw core::InputError("--methods is empty");
  for (const std::string& m : o.methods) {
    const auto& known = benefitMethods();
    if (std::find(known.begin(), known.end(), m) == known.end())
      throw core::InputError("unknown method '" + m + "' in --methods, expected none, gaussian, " +
                             "paper or contact");
    if (!seen.insert(m).second) throw core::InputError("method '" + m + "' repeated in --methods");
  }
  if (o.originals.empty()) throw core::InputError("--originals is empty");
  for (const int n : o.originals)
    if (n < 1) throw core::InputError("--originals must be at least 1, got " + std::to_string(n));
  if (o.augmentations < 0)
    throw core::InputError("--augmentations must be ≥ 0, got " + std::to_string(o.augmentations));
  if (o.seeds < 1)
    throw core::InputError("--seeds must be at least 1, got " + std::to_string(o.seeds));
  if (o.test < 20)
    throw core::InputError("--test must be at least 20, got " + std::to_string(o.test));
  const int largest = *std::max_element(o.originals.begin(), o.originals.end());
  if (o.pool != 0 && o.pool < largest)
    throw core::InputError("--pool " + std::to_string(o.pool) + " is smaller than the largest N (" +
                           std::to_string(largest) + ")");
  if (o.mlp.steps < 1)
    throw core::InputError("--steps must be at least 1, got " + std::to_string(o.mlp.steps));
  if (o.agreement < 0)
    throw core::InputError("--agreement must be ≥ 0, got " + std::to_string(o.agreement));
  if (o.threads < 0)
    throw core::InputError("-j must be ≥ 0 (0: all cores), got " + std::to_string(o.threads));
}

BenefitResult runBenefit(const BenefitOptions& o) {
  validateBenefitOptions(o);
  BenefitResult result;
  result.options = o;
  std::vector<int> sizes = o.originals;
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  result.options.originals = sizes;
  const int largest = sizes.back();
  const int pool_count = o.pool ? o.pool : 2 * largest;

  // Data: the scene, its recorded states, the pool and the test set.
  auto start = std::chrono::steady_clock::now();
  const std::shared_ptr<const SceneResources> resources = loadSceneResources(o.scene, o.cache);
  const augment::Scene& scene = resources->scene;
  result.scene_name = scene.name;
  if (scene.examples_dir.empty())
    throw core::InputError(scene.file, "names no examples folder, so there are no recordings");
  augment::TransitionContext context;
  context.scene = &scene;
  context.sdf = &resources->sdf;
  context.robot = resources->robot ? &*resources->robot : nullptr;
  context.collision = resources->robot_collision.get();
  for (const auto& file : recordingFiles(scene.examples_dir))
    for (const augment::State& s : loadExampleFor(file, *resources).states)
      context.sources.push_back(s);
  const DrawnSet pool =
      drawTransitions(context, o.transitions, o.seed, "pool", pool_count, o.threads);
  const DrawnSet test = drawTransitions(context, o.transitions, o.seed, "test", o.test, o.threads);
  result.failed_draws = pool.failed + test.failed;
  result.pool = int(pool.examples.size());
  result.test = int(test.examples.size());
  if (result.pool < largest)
    throw core::InputError(
        scene.file, "only " + std::to_string(result.pool) + " of " + std::to_string(pool_count) +
                        " transitions could be drawn, fewer than N = " + std::to_string(largest));
  result.pool_close_share = closeShare(pool.examples);
  result.test_close_share = closeShare(test.examples);
  if (result.test < 20 || result.test_close_share == 0 || result.test_close_share == 1)
    throw core::InputError(scene.file, std::to_string(result.test) + " test transitions with " +
                                           format("%.0f%%", 100 * result.test_close_share) +
                                           " close: too few, or one label only, to score on");
  const int columns = transitionFeatureCount(scene.rope.points);
  std::vector<Eigen::VectorXf> pool_rows;
  for (const Example& e : pool.examples) pool_rows.push_back(transitionFeatures(e, resources->sdf));
  Eigen::MatrixXf test_x(result.test, columns);
  std::vector<int> test_y;
  for (int i = 0; i < result.test; ++i) {
    test_x.row(i) = transitionFeatures(test.examples[size_t(i)], resources->sdf).transpose();
    test_y.push_back(closeLabel(test.examples[size_t(i)]));
  }
  std::vector<std::vector<int>> picks;  // per seed: the pool indices, the first N for each N
  std::set<int> used;
  for (int s = 0; s < o.seeds; ++s) {
    augment::Rng rng(augment::augmentationSeed(o.seed, "benefit-split", s, 0));
    std::vector<int> order = augment::randomPermutation(result.pool, rng);
    order.resize(size_t(largest));
    used.insert(order.begin(), order.end());
    picks.push_back(std::move(order));
  }
  result.seconds_data = secondsSince(start);

  // Augmentations of every used original, per augmenting method.
  start = std::chrono::steady_clock::now();
  std::vector<std::string> augmenting;
  for (const std::string& m : o.methods)
    if (m != "none") augmenting.push_back(m);
  const std::vector<int> used_list(used.begin(), used.end());
  const int tasks = int(augmenting.size() * used_list.size());
  std::vector<AugmentedOriginal> augmented(static_cast<size_t>(tasks));
  if (o.augmentations > 0)
    parallelFor(
        tasks, o.threads,
        [&](int t) {
          const int m = t / int(used_list.size()), i = used_list[size_t(t) % used_list.size()];
          augmented[size_t(t)] =
              augmentOriginal(*resources, pool.examples[size_t(i)], augmenting[size_t(m)], o);
        },
        progressBar("originals augmented"));
  // augmentationsOf[m][pool index]
  std::vector<std::vector<const AugmentedOriginal*>> augmentations_of(
      augmenting.size(), std::vector<const AugmentedOriginal*>(size_t(result.pool), nullptr));
  for (int t = 0; t < tasks && o.augmentations > 0; ++t)
    augmentations_of[size_t(t) / used_list.size()]
                    [size_t(used_list[size_t(t) % used_list.size()])] = &augmented[size_t(t)];
  for (const std::string& m : o.methods) {
    MethodSummary summary;
    summary.method = m;
    const auto at = std::find(augmenting.begin(), augmenting.end(), m);
    if (at != augmenting.end() && o.augmentations > 0)
      for (const int i : used_list) {
        const AugmentedOriginal& a = *augmentations_of[size_t(at - augmenting.begin())][size_t(i)];
        summary.attempted += a.attempted;
        summary.accepted += a.accepted;
        summary.used += long(a.rows.size());
        summary.checked += a.checked;
        summary.agreed += a.agreed;
        summary.seconds += a.seconds;
      }
    result.methods.push_back(summary);
  }
  result.seconds_augment = secondsSince(start);

  // Classifiers: one per (seed, N, method), in that slot order.
  start = std::chrono::steady_clock::now();
  const int n_methods = int(o.methods.size()), n_sizes = int(sizes.size());
  const int trainings = o.seeds * n_sizes * n_methods;
  std::vector<BinaryMetrics> metrics(static_cast<size_t>(trainings));
  std::vector<double> examples(static_cast<size_t>(trainings));
  parallelFor(
      trainings, o.threads,
      [&](int t) {
        const int s = t / (n_sizes * n_methods), k = (t / n_methods) % n_sizes, m = t % n_methods;
        const auto at = std::find(augmenting.begin(), augmenting.end(), o.methods[size_t(m)]);
        std::vector<const Eigen::VectorXf*> rows;
        std::vector<int> labels;
        for (int j = 0; j < sizes[size_t(k)]; ++j) {
          const int i = picks[size_t(s)][size_t(j)];
          const int label = closeLabel(pool.examples[size_t(i)]);
          rows.push_back(&pool_rows[size_t(i)]);
          labels.push_back(label);
          if (at == augmenting.end() || o.augmentations == 0) continue;
          for (const Eigen::VectorXf& r :
               augmentations_of[size_t(at - augmenting.begin())][size_t(i)]->rows) {
            rows.push_back(&r);
            labels.push_back(label);
          }
        }
        const MlpClassifier model = MlpClassifier::train(
            stack(rows, columns), labels, o.mlp,
            augment::augmentationSeed(o.seed, "benefit-classifier", s, sizes[size_t(k)]));
        metrics[size_t(t)] = binaryMetrics(model.predict(test_x), test_y);
        examples[size_t(t)] = double(rows.size());
      },
      progressBar("classifiers"));
  const auto none = std::find(o.methods.begin(), o.methods.end(), "none");
  for (int m = 0; m < n_methods; ++m) {
    for (int k = 0; k < n_sizes; ++k) {
      BenefitCell cell;
      cell.method = o.methods[size_t(m)];
      cell.originals = sizes[size_t(k)];
      std::vector<double> acc, bal, auc;
      std::vector<BinaryMetrics> base;
      for (int s = 0; s < o.seeds; ++s) {
        const size_t t = size_t((s * n_sizes + k) * n_methods + m);
        cell.per_seed.push_back(metrics[t]);
        acc.push_back(metrics[t].accuracy);
        bal.push_back(metrics[t].balanced_accuracy);
        auc.push_back(metrics[t].auc);
        cell.training_examples += examples[t] / o.seeds;
        if (none != o.methods.end())
          base.push_back(
              metrics[size_t((s * n_sizes + k) * n_methods + (none - o.methods.begin()))]);
      }
      cell.accuracy = meanInterval(acc);
      cell.balanced_accuracy = meanInterval(bal);
      cell.auc = meanInterval(auc);
      if (!base.empty()) {
        cell.balanced_gain = pairedGain(cell.per_seed, base, &BinaryMetrics::balanced_accuracy);
        cell.auc_gain = pairedGain(cell.per_seed, base, &BinaryMetrics::auc);
      }
      result.cells.push_back(std::move(cell));
    }
  }
  result.seconds_train = secondsSince(start);
  return result;
}

nlohmann::ordered_json benefitJson(const BenefitResult& r) {
  const BenefitOptions& o = r.options;
  nlohmann::ordered_json j;
  j["format"] = "augscope.benefit";
  j["version"] = 1;
  j["scene"] = r.scene_name;
  j["seed"] = o.seed;
  j["seeds"] = o.seeds;
  j["originals"] = o.originals;
  j["augmentations"] = o.augmentations;
  j["methods"] = o.methods;
  j["label"] =
      "is_close: mean point distance < 0.05 m between the free-space and the true next rope";
  j["pool"] = {{"transitions", r.pool}, {"close_share", r.pool_close_share}};
  j["test"] = {{"transitions", r.test}, {"close_share", r.test_close_share}};
  j["failed_draws"] = r.failed_draws;
  j["classifier"] = {{"hidden", o.mlp.hidden},
                     {"steps", o.mlp.steps},
                     {"batch", o.mlp.batch},
                     {"learning_rate", o.mlp.learning_rate},
                     {"features",
                      "rope - centroid, grippers - centroid, action - grippers, SDF and "
                      "its gradient at the rope points"}};
  nlohmann::ordered_json methods = nlohmann::ordered_json::array();
  for (const MethodSummary& m : r.methods)
    methods.push_back({{"method", m.method},
                       {"attempted", m.attempted},
                       {"accepted", m.accepted},
                       {"used_for_training", m.used},
                       {"labels_checked", m.checked},
                       {"labels_agreed", m.agreed},
                       {"agreement", m.checked ? double(m.agreed) / double(m.checked) : 0.0},
                       {"worker_seconds", m.seconds}});
  j["augmentation"] = methods;
  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (const BenefitCell& c : r.cells) {
    nlohmann::ordered_json seeds = nlohmann::ordered_json::array();
    for (const BinaryMetrics& m : c.per_seed)
      seeds.push_back(
          {{"accuracy", m.accuracy}, {"balanced_accuracy", m.balanced_accuracy}, {"auc", m.auc}});
    cells.push_back({{"method", c.method},
                     {"originals", c.originals},
                     {"training_examples", c.training_examples},
                     {"accuracy", intervalJson(c.accuracy)},
                     {"balanced_accuracy", intervalJson(c.balanced_accuracy)},
                     {"auc", intervalJson(c.auc)},
                     {"balanced_accuracy_gain_over_none", intervalJson(c.balanced_gain)},
                     {"auc_gain_over_none", intervalJson(c.auc_gain)},
                     {"per_seed", seeds}});
  }
  j["results"] = cells;
  j["seconds"] = {
      {"data", r.seconds_data}, {"augment", r.seconds_augment}, {"train", r.seconds_train}};
  return j;
}

std::string benefitCsv(const BenefitResult& r) {
  std::string s =
      "method,originals,training_examples,accuracy,accuracy_lo,accuracy_hi,balanced_accuracy,"
      "balanced_accuracy_lo,balanced_accuracy_hi,auc,auc_lo,auc_hi,auc_gain,auc_gain_lo,"
      "auc_gain_hi,label_agreement\n";
  for (const BenefitCell& c : r.cells) {
    double agreement = 0;
    for (const MethodSummary& m : r.methods)
      if (m.method == c.method && m.checked) agreement = double(m.agreed) / double(m.checked);
    s += c.method + "," + std::to_string(c.originals) + "," + format("%.1f", c.training_examples);
    for (const augment::Interval* i : {&c.accuracy, &c.balanced_accuracy, &c.auc, &c.auc_gain})
      s += "," + format("%.4f", i->value) + "," + format("%.4f", i->lo) + "," +
           format("%.4f", i->hi);
    s += "," + (c.method == "none" ? std::string() : format("%.4f", agreement)) + "\n";
  }
  return s;
}

std::string benefitTable(const BenefitResult& r) {
  std::string s =
      "| method | N | training examples | balanced accuracy | AUC | AUC − none |\n"
      "|---|---|---|---|---|---|\n";
  for (const BenefitCell& c : r.cells)
    s += "| " + c.method + " | " + std::to_string(c.originals) + " | " +
         format("%.0f", c.training_examples) + " | " + intervalText(c.balanced_accuracy) + " | " +
         intervalText(c.auc) + " | " + (c.method == "none" ? "" : intervalText(c.auc_gain)) +
         " |\n";
  s += "\n| method | accepted / attempted | kept labels the simulator agrees with "
       "|\n|---|---|---|\n";
  for (const MethodSummary& m : r.methods) {
    if (m.method == "none") continue;
    s += "| " + m.method + " | " + std::to_string(m.accepted) + " / " +
         std::to_string(m.attempted) + " | " + std::to_string(m.agreed) + " / " +
         std::to_string(m.checked) +
         (m.checked ? format(" (%.1f%%)", 100.0 * double(m.agreed) / double(m.checked)) : "") +
         " |\n";
  }
  return s;
}

}  // namespace pipeline
