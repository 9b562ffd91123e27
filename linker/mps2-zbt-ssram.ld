/* Memory map of the MPS2 FPGA images that QEMU emulates as mps2-an385
 * (Cortex-M3) and mps2-an500 (Cortex-M7): both put ZBT SSRAM1 (4 MiB) at
 * 0x00000000 as code memory and ZBT SSRAM2/3 (4 MiB) at 0x20000000 as data
 * memory. One script serves both boards (docs/firmware.md has the table).
 *
 *   0x00000000  FLASH_CODE    1.75 MiB  vectors, .text, .rodata, .init_array,
 *                                       the initial values of .data
 *   0x001C0000  FLASH_SCRIPT  256 KiB   .run_script: the embedded operator
 *                                       script (hal/common/run_script.hpp)
 *   0x00200000  FLASH_TABLES  2 MiB     .table_image: the table image
 *                                       (core/tables/image_format.hpp)
 *   0x20000000  RAM           4 MiB     .data, .bss, then the stack up to the top
 *
 * The two slots have fixed addresses and their own ELF segments, so a site's
 * tables (or a test's script) can be reflashed without rebuilding or
 * relinking code: `arm-none-eabi-objcopy --update-section
 * .table_image=site.bin fw.elf site.elf`, or write the raw image at
 * 0x00200000. The firmware reads the slots at these addresses; the image's
 * own header says how many bytes are valid. The table slot holds an image of
 * at most 2,097,152 bytes: the paper's site (1.6e6 voxels of one byte, 957
 * spheres of 16 bytes, headers) is about 1.66 MB.
 *
 * No heap: nothing here defines `end`, `_end` or a heap region, and the
 * firmware links with -nostdlib and no libc, so malloc, operator new and
 * _sbrk have no definition and any use of them fails to link.
 */

MEMORY
{
  FLASH_CODE   (rx)  : ORIGIN = 0x00000000, LENGTH = 0x001C0000
  FLASH_SCRIPT (r)   : ORIGIN = 0x001C0000, LENGTH = 0x00040000
  FLASH_TABLES (r)   : ORIGIN = 0x00200000, LENGTH = 0x00200000
  RAM          (rwx) : ORIGIN = 0x20000000, LENGTH = 0x00400000
}

/* The fixed slot addresses and sizes, for the firmware (hal/mps2) and tools. */
__run_script_slot = ORIGIN(FLASH_SCRIPT);
__run_script_slot_bytes = LENGTH(FLASH_SCRIPT);
__table_image_slot = ORIGIN(FLASH_TABLES);
__table_image_slot_bytes = LENGTH(FLASH_TABLES);

/* The cycle's measured worst case is under 2 KiB (out/firmware/report.md);
 * the stack is everything above .bss and must be at least this big. */
__stack_min_bytes = 64K;

ENTRY(Reset_Handler)

PHDRS
{
  code   PT_LOAD FLAGS(5);  /* R X */
  data   PT_LOAD FLAGS(6);  /* R W: .data, loaded at its flash address */
  script PT_LOAD FLAGS(4);  /* R */
  tables PT_LOAD FLAGS(4);  /* R */
  zero   PT_LOAD FLAGS(6);  /* R W: .bss and the stack, nothing in the file */
}

SECTIONS
{
  .vectors ORIGIN(FLASH_CODE) :
  {
    KEEP(*(.vectors))
  } > FLASH_CODE :code

  .text :
  {
    *(.text .text.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
  } > FLASH_CODE :code

  .rodata :
  {
    . = ALIGN(4);
    *(.rodata .rodata.*)
  } > FLASH_CODE :code

  /* libgcc's helpers may carry unwind index entries; the project has none. */
  .ARM.exidx :
  {
    *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*)
  } > FLASH_CODE :code

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT_BY_INIT_PRIORITY(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH_CODE :code

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH_CODE :data
  __data_load = LOADADDR(.data);

  .run_script ORIGIN(FLASH_SCRIPT) :
  {
    KEEP(*(.run_script))
  } > FLASH_SCRIPT :script

  .table_image ORIGIN(FLASH_TABLES) :
  {
    KEEP(*(.table_image))
  } > FLASH_TABLES :tables

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM :zero

  /* The main stack takes the rest of RAM; it grows down from the top. */
  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = ORIGIN(RAM) + LENGTH(RAM);
    __stack_top = .;
  } > RAM :zero

  /* Anything the libraries would need from a C runtime we do not have. */
  /DISCARD/ :
  {
    *(.ARM.extab* .gnu.linkonce.armextab.*)
  }
}

ASSERT(ADDR(.vectors) == 0, "the vector table must be at 0x00000000 (VTOR reset value)")
ASSERT(__data_load + SIZEOF(.data) <= ORIGIN(FLASH_CODE) + LENGTH(FLASH_CODE),
       "code, constants and .data do not fit below the run-script slot at 0x001C0000")
ASSERT(SIZEOF(.run_script) <= LENGTH(FLASH_SCRIPT), "the embedded run script exceeds its 256 KiB slot")
ASSERT(SIZEOF(.table_image) <= LENGTH(FLASH_TABLES), "the embedded table image exceeds its 2 MiB slot")
ASSERT(__stack_top - __stack_limit >= __stack_min_bytes,
       ".data + .bss leave less than the minimum stack (__stack_min_bytes) in RAM")
ASSERT(!DEFINED(_sbrk) && !DEFINED(malloc) && !DEFINED(end),
       "no heap on the target: _sbrk, malloc or end is defined (was a libc or nosys.specs linked?)")
