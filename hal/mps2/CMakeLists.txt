# The board backend of the HAL for the MPS2 boards in QEMU (board builds only).
add_library(stickslip_hal_mps2 STATIC
  console.cpp
  link_uart.cpp
  mps2_hal.cpp
  semihosting.cpp
)
target_include_directories(stickslip_hal_mps2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_hal_mps2 PUBLIC stickslip_hal_api stickslip_hal_common stickslip_core
                      PRIVATE stickslip_warnings stickslip_embedded_rules)
target_compile_definitions(stickslip_hal_mps2 PRIVATE
  STICKSLIP_BOARD_NAME="${STICKSLIP_BOARD}"
  STICKSLIP_SEMIHOSTING=$<BOOL:${STICKSLIP_SEMIHOSTING}>
  STICKSLIP_EXPECTED_MACHINE_ID=${STICKSLIP_EXPECTED_MACHINE_ID}u)
