/* Arm MPS2 with the AN386 image (Cortex-M4F). QEMU gives 4 MiB of SSRAM at 0 (where the
   image is loaded: the "flash" here) and 4 MiB at 0x20000000; 64 KiB of the latter is used
   as RAM, which keeps stack painting quick and is still far more than the renderer needs. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
