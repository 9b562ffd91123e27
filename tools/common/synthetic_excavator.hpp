// The kinematics of the synthetic 20-t excavator that the tests and the
// synthetic benchmark scene share (boom 5.7 m, stick 2.9 m, bucket 1.5 m),
// so the two cannot drift apart.
#pragma once

#include "core/kinematics/excavator_params.hpp"

namespace tools {

core::ExcavatorParams SyntheticExcavatorParams();

}  // namespace tools
