# The firmware image's budget, half the chip each: the `avr` preset's build checks it (this
# directory's CMakeLists.txt), and so does the host build's test of the HIL image (hil/).
set(GAITLAB_FLASH_BUDGET 16384 CACHE STRING "flash budget in bytes (half the chip)")
set(GAITLAB_RAM_BUDGET 1024 CACHE STRING "static RAM budget in bytes (half the chip)")
