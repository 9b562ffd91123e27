// The small table image the run-script harness drives and the image seeds
// start from: the test excavator over a corner stencil, 10 x 8 x 6 voxels
// at 1.5 m (an image of 1.7 KB), so one input costs microseconds, not a whole map.
#pragma once

#include "host_tests/support/test_tables.hpp"

namespace fuzz {

inline test_support::MapSpec SmallMapSpec() {
  test_support::MapSpec spec;
  spec.origin_m[0] = -4;
  spec.origin_m[1] = -6;
  spec.origin_m[2] = -3;
  spec.n[0] = 10;
  spec.n[1] = 8;
  spec.n[2] = 6;
  spec.voxel_m = 1.5;
  return spec;
}

inline test_support::TestTables SmallTables() {
  return test_support::MakeTables(
      test_support::TestContents(SmallMapSpec(), test_support::CornerStencil(8.0, -1.8, 4.0)));
}

}  // namespace fuzz
