# The firmware image's budget, about half the chip each: the `avr` preset's build checks it (this
# directory's CMakeLists.txt), and so does the host build's test of the HIL image (hil/).
# Flash 17 KB, not 16: the protocol's conformance (retransmissions recognised by CRC, HOLD_POSE's
# limit checks, STOP's release), the receive-loss report (EVENT rx_overrun), the watchdog fed by
# ticks only, an IK solver per board, and the steering (SET_STEERING's per-side stride scale,
# slewed in the trial's pose) with LIMP need more than half the chip's 32 KB.
set(GAITLAB_FLASH_BUDGET 17408 CACHE STRING "flash budget in bytes")
set(GAITLAB_RAM_BUDGET 1024 CACHE STRING "static RAM budget in bytes (half the chip)")
