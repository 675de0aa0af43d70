# The firmware image's budget, about half the chip each: the `avr` preset's build checks it (this
# directory's CMakeLists.txt), and so does the host build's test of the HIL image (hil/).
# Flash 17 KB, not 16: the protocol's conformance (retransmissions recognised by CRC, HOLD_POSE's
# limit checks, STOP's release), the receive-loss report (EVENT rx_overrun), the watchdog fed by
# ticks only, an IK solver per board, and the steering (SET_STEERING's per-side stride scale,
# taken by each leg where its foot passes x_offset) with LIMP need more than half the chip's 32 KB.
# Cache entries (every directory of the build sees them, bench/avr included), forced so that a
# build directory configured before a change of budget takes the new figure when reconfigured.
set(GAITLAB_FLASH_BUDGET 17408 CACHE STRING "flash budget in bytes" FORCE)
set(GAITLAB_RAM_BUDGET 1024 CACHE STRING "static RAM budget in bytes (half the chip)" FORCE)
