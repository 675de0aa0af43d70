# The firmware image's budget, about half the chip each: the `avr` preset's build checks it (this
# directory's CMakeLists.txt), and so does the host build's test of the HIL image (hil/).
# Flash 17 KB, not 16: the protocol's conformance (retransmissions recognised by CRC, HOLD_POSE's
# limit checks, STOP's release), the receive-loss report (EVENT rx_overrun), the watchdog fed by
# ticks only, an IK solver per board, and the steering (SET_STEERING's per-side stride scale,
# taken by each leg where its foot passes x_offset) with LIMP need more than half the chip's 32 KB.
# Plain variables, not cache entries: a build directory configured before a change of budget
# takes the new figure when it is reconfigured.
set(GAITLAB_FLASH_BUDGET 17408)  # bytes
set(GAITLAB_RAM_BUDGET 1024)     # bytes of static RAM (half the chip)
