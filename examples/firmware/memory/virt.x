/* QEMU's RISC-V `virt` board, started with `-bios none`: DRAM at 0x80000000, where the reset
   code jumps. Its first 4 MiB stand in for flash (code and constants), the next 64 KiB are
   RAM; riscv-rt copies .data there at start-up, as on a part with real flash. */
MEMORY
{
  FLASH : ORIGIN = 0x80000000, LENGTH = 4M
  RAM   : ORIGIN = 0x80400000, LENGTH = 64K
}

REGION_ALIAS("REGION_TEXT", FLASH);
REGION_ALIAS("REGION_RODATA", FLASH);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_BSS", RAM);
REGION_ALIAS("REGION_HEAP", RAM);
REGION_ALIAS("REGION_STACK", RAM);

/* The firmware aborts on a panic and never unwinds: the unwind tables of the precompiled
   core and compiler_builtins (which riscv-rt's link.x would place in flash) are dropped. */
SECTIONS
{
  /DISCARD/ : { *(.eh_frame) *(.eh_frame_hdr) }
}
