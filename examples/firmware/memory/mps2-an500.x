/* Arm MPS2 with the AN500 image (Cortex-M7, FPv5-D16: double precision in hardware). QEMU
   maps its memory as for the AN386: 4 MiB of SSRAM at 0 (where the image is loaded: the
   "flash" here) and 4 MiB at 0x20000000, of which 64 KiB is used as RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
