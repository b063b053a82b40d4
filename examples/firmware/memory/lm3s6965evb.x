/* TI Stellaris LM3S6965 evaluation board (Cortex-M3): 256 KiB flash at 0, 64 KiB SRAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
