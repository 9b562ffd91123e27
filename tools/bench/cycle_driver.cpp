// stickslip-bench-cycle: exactly one controller step (or one whole-model
// clearance evaluation) after setup, for instruction counts under
//
//   valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no
//            stickslip-bench-cycle --image scene.img --case worst
//
// Callgrind collects only around the measured call (client requests), so the
// setup, the case search and one warm-up call are not counted. Prints one
// line of key=value facts about the measured call for the report.
//
//   stickslip-bench-cycle (--image FILE | --synthetic [--voxel M]) --case nominal|sticky|worst|clearance
#include <cstdio>
#include <iostream>
#include <string>

#include "core/clearance/clearance.hpp"
#include "core/cycle/controller.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/bench/cases.hpp"
#include "tools/bench/scene.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define STICKSLIP_HAVE_CALLGRIND 1
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#define CALLGRIND_TOGGLE_COLLECT
#define RUNNING_ON_VALGRIND 0
#define STICKSLIP_HAVE_CALLGRIND 0
#endif

namespace {

// Kept out of line so the measured region is exactly one call.
__attribute__((noinline)) void MeasuredStep(const core::TablesView& t, const core::ControllerConfig& config,
                                            core::ControllerState& state, const core::CycleInput& in,
                                            core::CycleOutput& out) {
  CALLGRIND_START_INSTRUMENTATION;
  CALLGRIND_TOGGLE_COLLECT;
  core::Step(t, config, state, in, out);
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_STOP_INSTRUMENTATION;
}

__attribute__((noinline)) void MeasuredClearance(const core::TablesView& t, const core::PoseUm* poses,
                                                 core::ClearanceReport& r, core::WorkCounter& work) {
  CALLGRIND_START_INSTRUMENTATION;
  CALLGRIND_TOGGLE_COLLECT;
  core::EvaluateClearance(t.map, t.model, poses, r, work);
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_STOP_INSTRUMENTATION;
}

int Run(int argc, char** argv) {
  const tools::CliArgs args(argc, argv, 1, {"--image", "--case", "--voxel"}, {"--synthetic", "--help"});
  if (args.Flag("--help")) {
    std::cout << "usage: stickslip-bench-cycle (--image FILE | --synthetic [--voxel M]) "
                 "--case nominal|sticky|worst|clearance\n";
    return 0;
  }
  const std::string which = args.Value("--case");
  if (which != "nominal" && which != "sticky" && which != "worst" && which != "clearance") {
    throw tools::ToolError("command line", "--case",
                           "expected nominal, sticky, worst or clearance, found \"" + which + "\"");
  }
  if (args.Has("--image") == args.Flag("--synthetic")) {
    throw tools::ToolError("command line", "--image", "give exactly one of --image FILE and --synthetic");
  }
  const tools::bench::Scene scene = args.Has("--image")
                                        ? tools::bench::LoadImageScene(args.Value("--image"))
                                        : tools::bench::BuildSyntheticScene(args.Number("--voxel", 0.15, 0.02, 5));
  const tools::bench::Cases cases = tools::bench::FindCases(scene);
  const tools::bench::CycleCase& c = which == "nominal"  ? cases.nominal
                                     : which == "sticky" ? cases.sticky
                                                         : cases.worst;
  const std::uint32_t spheres = scene.sphere_count();
  const std::uint32_t bucket = scene.tables.model.links[core::kLinkBucket].sphere_count;

  if (which == "clearance") {
    const core::ExcavatorPoses fk = core::ForwardKinematics(scene.tables.kinematics, c.input.measured);
    core::ClearanceReport r{};
    core::WorkCounter warm, work;
    core::EvaluateClearance(scene.tables.map, scene.tables.model, fk.link, r, warm);  // warm-up
    MeasuredClearance(scene.tables, fk.link, r, work);
    std::printf(
        "case=clearance spheres=%u checks=1 voxel_reads=%u bucket_spheres=%u min_clearance_um=%d callgrind=%d\n",
        spheres, work.voxel_reads, bucket, r.manipulator_um, STICKSLIP_HAVE_CALLGRIND);
    return 0;
  }

  core::ControllerState state{};
  if (core::InitController(scene.tables, c.config, state) != core::Status::kOk) {
    throw tools::ToolError(scene.name, "controller", "InitController failed");
  }
  core::CycleOutput out{};
  core::Step(scene.tables, c.config, state, c.input, out);  // warm-up, not measured
  state.have_setpoint = false;
  MeasuredStep(scene.tables, c.config, state, c.input, out);
  const core::TelemetryRecord& t = out.telemetry;
  std::printf(
      "case=%s outcome=%s spheres=%u checks=%u voxel_reads=%u contact_spheres=%u bucket_spheres=%u "
      "voxel_read_bound=%u callgrind=%d\n",
      which.c_str(), core::FilterOutcomeName(t.outcome), spheres, c.checks, t.voxel_reads, t.contact_spheres, bucket,
      core::MaxVoxelReadsPerCycle(scene.tables.model), STICKSLIP_HAVE_CALLGRIND);
  if (t.outcome != c.output.telemetry.outcome) {
    std::cerr << "the measured step's outcome differs from the constructed case\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
