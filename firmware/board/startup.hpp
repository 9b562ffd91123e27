// What the board's startup code offers the rest of the board program.
#pragma once

#include <cstdint>

namespace firmware::board {

// Deepest use of the main stack so far (bytes), from the paint laid at reset
// over its top 64 KiB.
std::uint32_t StackHighWaterBytes();
// Size of the main stack: all RAM above .bss.
std::uint32_t StackCapacityBytes();

}  // namespace firmware::board
