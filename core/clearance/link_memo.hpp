// The last culled value of each link, with the pose and threshold it was
// computed for. A culled link value is a pure function of (map, link, pose,
// threshold), so a link whose pose has not changed (the tracks, always; the
// house and the rest when the joints before them hold) costs no reads: the
// same value, bit for bit. Lives as long as the map and the model (in the
// ClearanceEvaluator that binds them); Clear() when either changes.
#pragma once

#include <cstdint>

#include "core/fixed/rotation.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

struct LinkClearanceMemo {
  struct Entry {
    PoseUm pose;
    std::int32_t exact_below_um;
    std::int32_t value_um;
    bool valid;

    // Whether value_um is the link's value at this pose and threshold.
    bool Holds(const PoseUm& at, std::int32_t threshold_um) const {
      return valid && exact_below_um == threshold_um && pose == at;
    }
  };
  Entry link[kMaxLinks];

  void Clear() {
    for (auto& e : link) e.valid = false;
  }
};

}  // namespace core
