#include "augment/rope_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/input_error.h"

namespace augment {

RopeSimSettings ropeSimSettings(const Scene& scene) {
  RopeSimSettings settings;
  settings.points = scene.rope.points;
  settings.length = scene.rope.length;
  settings.radius = scene.rope.radius;
  return settings;
}

std::array<int, 2> heldIndices(const Scene& scene) {
  return {scene.robot.grippers[0].rope_index, scene.robot.grippers[1].rope_index};
}

RopeStats ropeStats(const SignedDistanceField& sdf, const Points& rope, double rest_length,
                    double radius, double contact_margin) {
  RopeStats stats;
  for (size_t i = 0; i + 1 < rope.size(); ++i) {
    const double strain = std::abs((rope[i + 1] - rope[i]).norm() / rest_length - 1.0);
    stats.max_strain = std::max(stats.max_strain, strain);
  }
  stats.min_sdf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < rope.size(); ++i) {
    const double d = sdf.value(rope[i]);
    if (d < stats.min_sdf) {
      stats.min_sdf = d;
      stats.min_sdf_index = static_cast<int>(i);
    }
    if (d < radius + contact_margin) ++stats.contacts;
  }
  return stats;
}

std::string RopeSimSummary::message() const {
  if (!ran) return "rope simulation not run";
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%d steps (%d moving), %s, %d length iterations, max strain %.4f, min SDF %.4f m "
                "at point %d, %d points in contact",
                steps, motion_steps, settled ? "settled" : "not settled (time limit)",
                length_iterations, stats.max_strain, stats.min_sdf, stats.min_sdf_index,
                stats.contacts);
  return buffer;
}

RopeSimulator::RopeSimulator(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                             const std::array<int, 2>& held)
    : sdf_(sdf), sampler_(sdf), settings_(settings), held_(held) {
  const int n = settings_.points;
  AUGSCOPE_CHECK(n >= 3, "rope needs at least 3 points, got %d", n);
  for (int k = 0; k < 2; ++k) {
    AUGSCOPE_CHECK(held_[k] >= 0 && held_[k] < n, "held index %d out of [0, %d)", held_[k], n);
  }
  AUGSCOPE_CHECK(held_[0] != held_[1], "both grippers hold point %d", held_[0]);
  AUGSCOPE_CHECK(settings_.dt > 0 && settings_.mass > 0 && settings_.length > 0,
                 "dt %g, mass %g, length %g must be positive", settings_.dt, settings_.mass,
                 settings_.length);
  rest_ = settings_.length / (n - 1);
  inv_mass_ = n / settings_.mass;
  x_.assign(n, Eigen::Vector3d::Zero());
  x_prev_ = x_;
  v_ = x_;
  w_.assign(n, inv_mass_);
  w_[held_[0]] = 0;
  w_[held_[1]] = 0;
  for (int i = 0; i < n; ++i)
    if (w_[i] != 0) free_.push_back(i);
  lambda_bend_.assign(n, 0.0);
  contact_depth_.assign(n, 0.0);
  contact_normal_ = x_;
  grippers_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

void RopeSimulator::pin(int i) {
  AUGSCOPE_CHECK(i >= 0 && i < settings_.points, "pinned index %d out of [0, %d)", i,
                 settings_.points);
  w_[i] = 0;
  std::erase(free_, i);
}

void RopeSimulator::reset(const Points& rope) {
  AUGSCOPE_CHECK(static_cast<int>(rope.size()) == settings_.points, "rope has %zu points, not %d",
                 rope.size(), settings_.points);
  x_ = rope;
  x_prev_ = rope;
  for (auto& v : v_) v.setZero();
  grippers_ = {x_[held_[0]], x_[held_[1]]};
  steps_ = 0;
}

void RopeSimulator::solveStretch(int i) {
  const double w1 = w_[i], w2 = w_[i + 1];
  const double wsum = w1 + w2;
  if (wsum == 0) return;
  const Eigen::Vector3d d = x_[i + 1] - x_[i];
  const double len = d.norm();
  if (len < 1e-12) return;
  const Eigen::Vector3d correction = ((len - rest_) / (wsum * len)) * d;
  x_[i] += w1 * correction;
  x_[i + 1] -= w2 * correction;
}

void RopeSimulator::solveBend(int i, double compliance_dt2) {
  // C = |x_{i+2} - x_i| - 2 rest; XPBD with the multiplier accumulated over the step's iterations.
  const double w1 = w_[i], w2 = w_[i + 2];
  const double wsum = w1 + w2;
  if (wsum == 0) return;
  const Eigen::Vector3d d = x_[i + 2] - x_[i];
  const double len = d.norm();
  if (len < 1e-12) return;
  const double c = len - 2 * rest_;
  const double dlambda = (-c - compliance_dt2 * lambda_bend_[i]) / (wsum + compliance_dt2);
  lambda_bend_[i] += dlambda;
  const Eigen::Vector3d n = d / len;
  x_[i] -= (w1 * dlambda) * n;
  x_[i + 2] += (w2 * dlambda) * n;
}

void RopeSimulator::solveCollisions(bool record_contacts) {
  const double r = settings_.radius;
  // Each point's push depends on its own position only: sample them all first, four at a time.
  sampleSdf(sampler_, x_.data(), free_.data(), free_.size(), &samples_);
  for (size_t k = 0; k < free_.size(); ++k) {
    const int i = free_[k];
    const double d = samples_.value[k];
    if (d >= r) continue;
    const Eigen::Vector3d gradient = samples_.gradient(k);
    const double gn = gradient.norm();
    if (gn < 1e-9) continue;  // no direction to leave along (flat SDF)
    const Eigen::Vector3d n = gradient / gn;
    const double depth = r - d;
    x_[i] += depth * n;
    if (record_contacts) {
      contact_depth_[i] += depth;
      contact_normal_[i] = n;
    }
  }
}

void RopeSimulator::step(const std::array<Eigen::Vector3d, 2>& grippers) {
  const double dt = settings_.dt;
  const double decay = std::exp(-settings_.damping * dt);
  const int n = settings_.points;
  grippers_ = grippers;
  for (int i = 0; i < n; ++i) {
    x_prev_[i] = x_[i];
    lambda_bend_[i] = 0;
    contact_depth_[i] = 0;
    if (w_[i] == 0) continue;
    v_[i] = decay * v_[i] + dt * settings_.gravity;
    x_[i] += dt * v_[i];
  }
  x_[held_[0]] = grippers_[0];
  x_[held_[1]] = grippers_[1];

  const double bend_compliance_dt2 = settings_.bending_compliance / (dt * dt);
  for (int it = 0; it < settings_.iterations; ++it) {
    // Alternate the sweep direction so neither end is favoured.
    if (it % 2 == 0) {
      for (int i = 0; i + 1 < n; ++i) solveStretch(i);
    } else {
      for (int i = n - 2; i >= 0; --i) solveStretch(i);
    }
    if (it % 2 == 0) {
      for (int i = 0; i + 2 < n; ++i) solveBend(i, bend_compliance_dt2);
    } else {
      for (int i = n - 3; i >= 0; --i) solveBend(i, bend_compliance_dt2);
    }
    if (it + 1 == settings_.iterations || settings_.collide_every_iteration) solveCollisions(true);
  }

  // Coulomb friction on the step's displacement: static when the tangential motion is within
  // friction * (total push-out), otherwise reduced by that amount.
  const double mu = settings_.friction;
  for (int i = 0; i < n; ++i) {
    if (contact_depth_[i] <= 0) continue;
    const Eigen::Vector3d& normal = contact_normal_[i];
    const Eigen::Vector3d dx = x_[i] - x_prev_[i];
    const Eigen::Vector3d tangential = dx - dx.dot(normal) * normal;
    const double t = tangential.norm();
    const double limit = mu * contact_depth_[i];
    if (t <= limit) {
      x_[i] -= tangential;
    } else {
      x_[i] -= (limit / t) * tangential;
    }
  }

  for (int i = 0; i < n; ++i) v_[i] = (x_[i] - x_prev_[i]) / dt;
  ++steps_;
}

int RopeSimulator::moveGrippers(const std::array<Eigen::Vector3d, 2>& targets) {
  const std::array<Eigen::Vector3d, 2> start = grippers_;
  const double distance = std::max((targets[0] - start[0]).norm(), (targets[1] - start[1]).norm());
  const int n = std::max(
      1, static_cast<int>(std::ceil(distance / (settings_.gripper_speed * settings_.dt) - 1e-9)));
  for (int s = 1; s <= n; ++s) {
    if (s == n) {
      step(targets);  // exactly at the targets, not within rounding of them
      break;
    }
    const double f = static_cast<double>(s) / n;
    step({start[0] + f * (targets[0] - start[0]), start[1] + f * (targets[1] - start[1])});
  }
  return n;
}

bool RopeSimulator::settle(double min_time, double max_time) {
  const int min_steps = static_cast<int>(std::ceil(min_time / settings_.dt - 1e-9));
  const int max_steps = static_cast<int>(std::ceil(max_time / settings_.dt - 1e-9));
  const std::array<Eigen::Vector3d, 2> hold = grippers_;
  for (int s = 1; s <= max_steps; ++s) {
    step(hold);
    if (s >= min_steps && s % 10 == 0 && maxSpeed() < settings_.rest_speed) return true;
  }
  return false;
}

int RopeSimulator::projectLengths() {
  int it = 0;
  const int n = settings_.points;
  for (; it < settings_.length_iterations; ++it) {
    if (maxStrainOver(true) <= settings_.length_tolerance) break;
    if (it % 2 == 0) {
      for (int i = 0; i + 1 < n; ++i) solveStretch(i);
    } else {
      for (int i = n - 2; i >= 0; --i) solveStretch(i);
    }
    solveCollisions(false);
  }
  for (int i = 0; i < n; ++i) {
    v_[i].setZero();
    x_prev_[i] = x_[i];
  }
  return it;
}

double RopeSimulator::maxSpeed() const {
  double speed2 = 0;
  for (int i = 0; i < settings_.points; ++i) {
    if (w_[i] != 0) speed2 = std::max(speed2, v_[i].squaredNorm());
  }
  return std::sqrt(speed2);
}

double RopeSimulator::kineticEnergy() const {
  double sum = 0;
  for (int i = 0; i < settings_.points; ++i) sum += v_[i].squaredNorm();
  return 0.5 * (settings_.mass / settings_.points) * sum;
}

double RopeSimulator::potentialEnergy() const {
  double sum = 0;
  for (int i = 0; i < settings_.points; ++i) sum -= settings_.gravity.dot(x_[i]);
  return (settings_.mass / settings_.points) * sum;
}

double RopeSimulator::maxStrain() const {
  return maxStrainOver(false);
}

double RopeSimulator::maxStrainOver(bool movable_only) const {
  double strain = 0;
  for (int i = 0; i + 1 < settings_.points; ++i) {
    if (movable_only && w_[i] + w_[i + 1] == 0) continue;
    strain = std::max(strain, std::abs((x_[i + 1] - x_[i]).norm() / rest_ - 1.0));
  }
  return strain;
}

namespace {

void fillSummary(const RopeSimulator& sim, const SignedDistanceField& sdf,
                 const RopeSimSettings& settings, int motion_steps, bool settled,
                 int length_iterations, RopeSimSummary* summary) {
  if (summary == nullptr) return;
  summary->ran = true;
  summary->steps = sim.steps();
  summary->motion_steps = motion_steps;
  summary->settled = settled;
  summary->length_iterations = length_iterations;
  summary->stats = ropeStats(sdf, sim.points(), sim.restLength(), settings.radius);
}

}  // namespace

Points simulateAction(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                      const Points& rope, const std::array<Eigen::Vector3d, 2>& grippers,
                      const Action& action, const std::array<int, 2>& held_indices,
                      RopeSimSummary* summary) {
  RopeSimulator sim(sdf, settings, held_indices);
  Points start = rope;
  start[held_indices[0]] = grippers[0];
  start[held_indices[1]] = grippers[1];
  sim.reset(start);
  const int motion_steps = sim.moveGrippers(action.grippers);
  const bool settled = sim.settle(settings.min_settle_time, settings.max_settle_time);
  const int length_iterations = sim.projectLengths();
  fillSummary(sim, sdf, settings, motion_steps, settled, length_iterations, summary);
  return sim.points();
}

Points settleRope(const SignedDistanceField& sdf, const RopeSimSettings& settings,
                  const Points& rope, const std::array<int, 2>& held_indices, double max_time,
                  RopeSimSummary* summary) {
  RopeSimulator sim(sdf, settings, held_indices);
  sim.reset(rope);
  const bool settled = sim.settle(settings.min_settle_time, max_time);
  const int length_iterations = sim.projectLengths();
  fillSummary(sim, sdf, settings, 0, settled, length_iterations, summary);
  return sim.points();
}

}  // namespace augment
