// The board's main(): the controller loop shared with the host simulator
// (firmware/controller_loop.cpp, which brings up the HAL itself through
// hal::Init()), then a footer for tests. Its return value becomes QEMU's
// exit code (semihosting), see hal/mps2/board.hpp.
#include "firmware/board/startup.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/mps2/board.hpp"
#include "hal/common/text_line.hpp"

int main() {
  const int result = firmware::RunController();
  hal::mps2::ConsoleWriteLine(hal::TextLine()
                                  .Text("STACK max_used=")
                                  .Dec(firmware::board::StackHighWaterBytes())
                                  .Text(" capacity=")
                                  .Dec(firmware::board::StackCapacityBytes())
                                  .c_str());
  hal::mps2::ConsoleWriteLine(hal::TextLine().Text("EXIT ").Dec(static_cast<std::uint32_t>(result)).c_str());
  return result == 0 ? hal::mps2::kExitOk : hal::mps2::kExitFaultLatched;
}
