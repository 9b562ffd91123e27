// The kinematics of the synthetic 20-t excavator that the tests and the
// synthetic benchmark scene share (boom 5.7 m, stick 2.9 m, bucket 1.5 m),
// so the two cannot drift apart.
#pragma once

#include "core/kinematics/excavator_params.hpp"

namespace tools {

core::ExcavatorParams SyntheticExcavatorParams();

// The same excavator as the firmware's board tests mount it: lower, with
// their own joint ranges and slower rates. Their start pose holds the bucket
// grid level with the bucket at 70 deg, past SyntheticExcavatorParams' 40 deg
// limit, and the board tests' expectations (the floor contact, the k test,
// the ROM test's byte count) are set on it.
core::ExcavatorParams BoardTestExcavatorParams();

}  // namespace tools
