# The board programs (board builds only): startup and fault handlers, the
# two flash slots, and the images
#   stickslip-fw.elf              the controller (firmware/controller_loop.cpp)
#   stickslip-fault-probe.elf     test: a CPU fault ends in the safe state
#   stickslip-watchdog-probe.elf  test: a missed kick ends in the safe state
#   stickslip-skip-checkpoint-probe.elf, stickslip-early-kick-probe.elf,
#   stickslip-rom-flip-probe.elf  tests: the controller itself, with one
#                                 fault injected at link time (--wrap)
#   stickslip-heap-probe.elf      test, never built by default: must not link
# plus stickslip-fw-code.bin (the code flash from 0x00000000, without the
# slots) and a link map per image.

# The slots get the files named by STICKSLIP_TABLE_IMAGE (through the table
# tools' stickslip_embed_tables_image(), into stickslip-fw only) and
# STICKSLIP_RUN_SCRIPT, or one erased block each: a board with nothing
# flashed refuses motion.
function(stickslip_slot_directive out_var file)
  if(file)
    if(NOT EXISTS "${file}")
      message(FATAL_ERROR "embedded slot file not found: ${file}")
    endif()
    set(${out_var} "  .incbin \"${file}\"" PARENT_SCOPE)
  else()
    set(${out_var} "  .fill 32, 4, 0xFFFFFFFF" PARENT_SCOPE)
  endif()
endfunction()
if(STICKSLIP_TABLE_IMAGE)
  # The table tools' own embedding (tools/tables_cli), for stickslip-fw below.
  if(NOT EXISTS "${STICKSLIP_TABLE_IMAGE}")
    message(FATAL_ERROR "STICKSLIP_TABLE_IMAGE not found: ${STICKSLIP_TABLE_IMAGE}")
  endif()
  include(${PROJECT_SOURCE_DIR}/tools/tables_cli/embed_tables_image.cmake)
  set(STICKSLIP_TABLE_IMAGE_DIRECTIVE "  /* stickslip-fw: stickslip_embed_tables_image(), the test probes: none */")
else()
  stickslip_slot_directive(STICKSLIP_TABLE_IMAGE_DIRECTIVE "")
endif()
stickslip_slot_directive(STICKSLIP_RUN_SCRIPT_DIRECTIVE "${STICKSLIP_RUN_SCRIPT}")
configure_file(slots.S.in ${CMAKE_CURRENT_BINARY_DIR}/slots.S @ONLY)
set(slot_files ${STICKSLIP_RUN_SCRIPT})
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/slots.S PROPERTIES OBJECT_DEPENDS "${slot_files}")

add_library(stickslip_board_startup OBJECT startup.cpp freestanding.cpp ${CMAKE_CURRENT_BINARY_DIR}/slots.S)
target_link_libraries(stickslip_board_startup PRIVATE stickslip_hal_mps2 stickslip_warnings stickslip_embedded_rules)
# The mem* loops must stay loops, not calls to themselves.
set_source_files_properties(freestanding.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)

function(stickslip_board_image name main_source)
  add_executable(${name} ${ARGN} ${main_source} $<TARGET_OBJECTS:stickslip_board_startup>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${STICKSLIP_LINKER_SCRIPT})
  target_link_options(${name} PRIVATE -T${STICKSLIP_LINKER_SCRIPT} -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  target_link_libraries(${name} PRIVATE stickslip_firmware_loop stickslip_hal_mps2 stickslip_hal_common stickslip_core
                        stickslip_warnings stickslip_embedded_rules gcc)
endfunction()

stickslip_board_image(stickslip-fw board_main.cpp)
if(STICKSLIP_TABLE_IMAGE)
  stickslip_embed_tables_image(stickslip-fw IMAGE ${STICKSLIP_TABLE_IMAGE})
endif()
add_custom_command(TARGET stickslip-fw POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary -R .table_image -R .run_script $<TARGET_FILE:stickslip-fw>
          ${CMAKE_CURRENT_BINARY_DIR}/stickslip-fw-code.bin
  COMMAND ${STICKSLIP_SIZE} -A $<TARGET_FILE:stickslip-fw>
  COMMENT "stickslip-fw.elf for ${STICKSLIP_BOARD}: sections")
stickslip_board_image(stickslip-fault-probe fault_probe_main.cpp)
stickslip_board_image(stickslip-watchdog-probe watchdog_probe_main.cpp)
stickslip_board_image(stickslip-heap-probe heap_probe_main.cpp)

# The run-time diagnostics' probes: the real main and loop, with one call
# intercepted by the linker (-Wl,--wrap=SYMBOL routes the loop's calls to
# __wrap_SYMBOL, the probe's, which may call the original as __real_SYMBOL).
set(wrap_pass _ZN8firmware11ProgramFlow4PassENS_10CheckpointE)
set(wrap_telemetry _ZN3hal13SendTelemetryERKN4core15TelemetryRecordE)
stickslip_board_image(stickslip-skip-checkpoint-probe board_main.cpp skip_checkpoint_probe.cpp)
target_link_options(stickslip-skip-checkpoint-probe PRIVATE -Wl,--wrap=${wrap_pass})
stickslip_board_image(stickslip-early-kick-probe board_main.cpp early_kick_probe.cpp)
target_link_options(stickslip-early-kick-probe PRIVATE -Wl,--wrap=${wrap_telemetry})
stickslip_board_image(stickslip-rom-flip-probe board_main.cpp rom_flip_probe.cpp)
target_link_options(stickslip-rom-flip-probe PRIVATE -Wl,--wrap=${wrap_telemetry})
set_target_properties(stickslip-heap-probe PROPERTIES EXCLUDE_FROM_ALL ON)
