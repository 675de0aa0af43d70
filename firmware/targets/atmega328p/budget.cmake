# The firmware image's budget, about half the chip each: the `avr` preset's build checks it (this
# directory's CMakeLists.txt), and so does the host build's test of the HIL image (hil/).
# Flash 16.5 KB, not 16: the protocol's conformance (retransmissions recognised by CRC, HOLD_POSE's
# limit checks, STOP's release), the receive-loss report (EVENT rx_overrun), the watchdog fed by
# ticks only and an IK solver per board make the image 16,624 B.
set(GAITLAB_FLASH_BUDGET 16896 CACHE STRING "flash budget in bytes")
set(GAITLAB_RAM_BUDGET 1024 CACHE STRING "static RAM budget in bytes (half the chip)")
