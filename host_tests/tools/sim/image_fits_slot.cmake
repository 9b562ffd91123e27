# cmake -DIMAGE=path -DSLOT_BYTES=n -P image_fits_slot.cmake: fails unless
# the table image fits the boards' table slot (linker/, docs/firmware.md).
file(SIZE "${IMAGE}" image_bytes)
if(image_bytes GREATER SLOT_BYTES)
  message(FATAL_ERROR "${IMAGE}: ${image_bytes} bytes, over the boards' ${SLOT_BYTES}-byte table slot")
endif()
message(STATUS "${IMAGE}: ${image_bytes} bytes, fits the ${SLOT_BYTES}-byte table slot")
