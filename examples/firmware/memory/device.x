/* cortex-m-rt's `device` feature includes this file to name the device's interrupt
   handlers. The firmware's own 32-entry interrupt table (src/board.rs) points every entry at
   DefaultHandler, so there is nothing to name. */
