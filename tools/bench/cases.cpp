#include "tools/bench/cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/clearance/clearance.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::bench {
namespace {

constexpr std::uint32_t kMaxDriveCycles = 3000;  // 15 m of teeth travel at full stick

struct Start {
  core::JointAngles q;
  double score;  // lower is better
};

bool Moved(core::FilterOutcome o) { return core::Moves(o); }

core::ControllerState FreshState(const Scene& scene, const core::ControllerConfig& config) {
  core::ControllerState state{};
  if (core::InitController(scene.tables, config, state) != core::Status::kOk) {
    throw ToolError(scene.name, "controller", "InitController refused the benchmark's tables or configuration");
  }
  return state;
}

// Runs the controller in closed loop with a perfect plant (measured = last
// setpoint) until `want` holds for a step's output.
template <typename Pred>
bool Drive(const Scene& scene, const core::ControllerConfig& config, core::JointAngles q,
           const core::OperatorCommand& command, Pred want, CycleCase& out) {
  core::ControllerState state = FreshState(scene, config);
  for (std::uint32_t n = 0; n < kMaxDriveCycles; ++n) {
    core::CycleInput in{q, true, command, core::link::LinkReport{}, std::uint64_t{n} * config.period_us};
    core::CycleOutput o{};
    core::Step(scene.tables, config, state, in, o);
    if (o.status == core::CycleStatus::kSafeState) return false;
    if (want(o)) {
      out.config = config;
      out.input = in;
      out.input.time_us = 0;
      out.output = RunFresh(scene, out);
      // A fresh state must give the same step: the case stands on its own.
      return out.output.telemetry.outcome == o.telemetry.outcome &&
             out.output.telemetry.contact_spheres == o.telemetry.contact_spheres;
    }
    if (!Moved(o.telemetry.outcome)) return false;
    q = o.setpoint;
  }
  return false;
}

// Free configurations with the bucket a little above an obstacle and every
// other link well clear: where the cases start.
std::vector<Start> ApproachStarts(const Scene& scene) {
  const core::ExcavatorParams& p = scene.tables.kinematics;
  const core::ManipulatorModel& model = scene.tables.model;
  const double k = scene.k_m;
  std::vector<Start> starts;
  auto in_limits = [&](std::uint32_t j, double deg) {
    return deg >= DegreesOf(p.joint_min[j]) && deg <= DegreesOf(p.joint_max[j]);
  };
  const double swings[] = {0, 15, -15, 30, -30, 45, -45, 60, -60, 90, -90, 120, -120, 150, -150, 180};
  for (const double swing : swings) {
    if (!in_limits(core::kSwing, swing) && !in_limits(core::kSwing, swing - 360)) continue;
    for (double boom = DegreesOf(p.joint_min[core::kBoom]); boom <= DegreesOf(p.joint_max[core::kBoom]); boom += 4) {
      for (double stick = DegreesOf(p.joint_min[core::kStick]); stick <= DegreesOf(p.joint_max[core::kStick]);
           stick += 6) {
        for (const double attitude : {-90.0, -70.0, -110.0, -50.0}) {
          const double bucket = attitude - boom - stick;
          if (!in_limits(core::kBucket, bucket)) continue;
          const core::JointAngles q{{AngleDeg(swing), AngleDeg(boom), AngleDeg(stick), AngleDeg(bucket)}};
          const core::ExcavatorPoses fk = core::ForwardKinematics(p, q);
          core::ClearanceReport r{};
          core::WorkCounter work;
          core::EvaluateClearance(scene.tables.map, model, fk.link, r, work);
          double others = 1e9;
          for (std::uint32_t l = 0; l < model.link_count; ++l) {
            if (l != core::kLinkBucket) others = std::min(others, r.link_um[l] * 1e-6);
          }
          const double bucket_min = r.link_um[core::kLinkBucket] * 1e-6;
          if (others < k + 0.5 || bucket_min < k + 0.25 || bucket_min > k + 0.9) continue;
          starts.push_back(
              {q, std::abs(swing) / 15.0 + std::abs(bucket_min - (k + 0.5)) + std::abs(attitude + 90) / 40});
        }
      }
    }
  }
  std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.score < b.score; });
  return starts;
}

double MaxBucketClearanceM(const Scene& scene, const core::JointAngles& q) {
  const core::ExcavatorPoses fk = core::ForwardKinematics(scene.tables.kinematics, q);
  std::vector<std::int32_t> c(scene.sphere_count());
  core::WorkCounter work;
  core::EvaluateSphereClearances(scene.tables.map, scene.tables.model, fk.link, c.data(),
                                 static_cast<std::uint32_t>(c.size()), work);
  std::uint32_t first = 0;
  for (std::uint32_t l = 0; l < core::kLinkBucket; ++l) first += scene.tables.model.links[l].sphere_count;
  std::int32_t m = std::numeric_limits<std::int32_t>::min();
  for (std::uint32_t s = 0; s < scene.tables.model.links[core::kLinkBucket].sphere_count; ++s) {
    m = std::max(m, c[first + s]);
  }
  return m * 1e-6;
}

}  // namespace

core::CycleOutput RunFresh(const Scene& scene, const CycleCase& c) {
  core::ControllerState state = FreshState(scene, c.config);
  core::CycleOutput o{};
  core::Step(scene.tables, c.config, state, c.input, o);
  return o;
}

std::string DescribeJoints(const core::JointAngles& q) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "swing %.2f°, boom %.2f°, stick %.2f°, bucket %.2f°", DegreesOf(q.q[0]),
                DegreesOf(q.q[1]), DegreesOf(q.q[2]), DegreesOf(q.q[3]));
  return buf;
}

namespace {

// Free motion (reach out, swing, lift) from the start.
bool FindNominal(const Scene& scene, const core::ControllerConfig& base, const core::JointAngles& q, Cases& cases) {
  const core::OperatorCommand away{600, 300, 500, 0, false};  // out, left, up
  cases.nominal.name = "nominal";
  cases.nominal.config = base;
  cases.nominal.input = {q, true, away, core::link::LinkReport{}, 0};
  cases.nominal.output = RunFresh(scene, cases.nominal);
  if (cases.nominal.output.telemetry.outcome != core::FilterOutcome::kFree) return false;
  cases.nominal.note = "free motion (reach out, swing, lift) with the bucket " +
                       std::to_string(cases.nominal.output.telemetry.link_clearance_um[core::kLinkBucket] / 1000) +
                       " mm clear";
  return true;
}

// The bucket sticky, driven down and out until the filter stops it.
bool FindStickyStop(const Scene& scene, const core::ControllerConfig& base, const core::JointAngles& q, Cases& cases) {
  const core::OperatorCommand dig{500, 300, -1000, 0, false};  // out, left, down
  core::ControllerConfig sticky = base;
  sticky.link_mode[core::kLinkBucket] = core::LinkMode::kSticky;
  cases.sticky.name = "sticky stop";
  if (!Drive(
          scene, sticky, q, dig,
          [](const core::CycleOutput& o) { return o.telemetry.outcome == core::FilterOutcome::kStuck; },
          cases.sticky)) {
    return false;
  }
  cases.sticky.note = "bucket configured sticky, driven down and out until the filter stops it";
  return true;
}

// Every bucket sphere below k at the candidate: k is raised above the
// bucket's largest clearance (the work of the step does not depend on k's
// value, only on which branch it takes).
bool FindWorstSlippery(const Scene& scene, const core::ControllerConfig& base, const core::JointAngles& q,
                       std::uint32_t bucket_spheres, Cases& cases) {
  const core::OperatorCommand push{1000, 300, -1000, 0, false};
  core::ControllerConfig worst = base;
  const double k_worst = MaxBucketClearanceM(scene, q) + 0.05;
  worst.k_um = static_cast<std::int32_t>(std::lround(k_worst * 1e6));
  cases.worst.name = "worst-case slippery";
  if (!Drive(
          scene, worst, q, push,
          [&](const core::CycleOutput& o) {
            const auto out = o.telemetry.outcome;
            return (core::IsSlide(out) || out == core::FilterOutcome::kRecheckFailed) &&
                   o.telemetry.contact_spheres == bucket_spheres;
          },
          cases.worst)) {
    return false;
  }
  char note[200];
  std::snprintf(note, sizeof note,
                "bucket slippery, k raised to %.3f m so that all %u bucket spheres are in contact; "
                "driven out, left and down until Λ and the re-check run",
                k_worst, bucket_spheres);
  cases.worst.note = note;
  return true;
}

}  // namespace

Cases FindCases(const Scene& scene) {
  const core::ManipulatorModel& model = scene.tables.model;
  if (model.link_count != core::kExcavatorLinkCount || model.links[core::kLinkBucket].sphere_count == 0) {
    throw ToolError(scene.name, "model", "the benchmarks need an excavator with a bucket");
  }
  const std::uint32_t bucket_spheres = model.links[core::kLinkBucket].sphere_count;
  const std::vector<Start> starts = ApproachStarts(scene);
  if (starts.empty()) {
    throw ToolError(scene.name, "cases", "no free configuration with the bucket just above an obstacle");
  }
  core::ControllerConfig base = core::DefaultControllerConfig();
  base.k_um = static_cast<std::int32_t>(std::lround(scene.k_m * 1e6));
  base.max_sphere_step_um = std::min(base.max_sphere_step_um, base.k_um);
  // Each case measures one whole decision in one step, as the algorithm's
  // cost: no work budget splits it (the budget's own figures come from the
  // boards, docs/cycle-budget.md "The work budget").
  base.cycle_work_budget = 0xFFFFFFFFU;

  const std::size_t tries = std::min<std::size_t>(starts.size(), 40);
  for (std::size_t t = 0; t < tries; ++t) {
    Cases cases;
    cases.approach = starts[t].q;
    if (!FindNominal(scene, base, starts[t].q, cases)) continue;
    if (!FindStickyStop(scene, base, starts[t].q, cases)) continue;
    if (!FindWorstSlippery(scene, base, starts[t].q, bucket_spheres, cases)) continue;
    for (CycleCase* c : {&cases.nominal, &cases.sticky, &cases.worst}) c->checks = c->output.telemetry.clearance_passes;
    return cases;
  }
  throw ToolError(
      scene.name, "cases",
      "could not construct the sticky and worst-case cycles from " + std::to_string(tries) + " start configurations");
}

std::vector<core::JointAngles> RandomConfigurations(const core::ExcavatorParams& p, std::size_t count,
                                                    std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<core::JointAngles> out;
  for (std::size_t n = 0; n < count; ++n) {
    core::JointAngles q{};
    for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
      std::uniform_real_distribution<double> u(DegreesOf(p.joint_min[j]), DegreesOf(p.joint_max[j]));
      q.q[j] = AngleDeg(u(rng));
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace tools::bench
