# ATmega328P figures on the simulated board (simavr): control-tick cost, servo edge jitter under
# UART + I2C load, flash and RAM use. Needs the HIL board library and the AVR images (hil/).
if(TARGET gaitlab_hil_board AND TARGET gaitlab_link)
  add_executable(avr_bench avr_bench.cpp)
  target_link_libraries(avr_bench PRIVATE gaitlab_hil_board gaitlab_link)
  target_compile_definitions(avr_bench PRIVATE
    GAITLAB_AVR_FW_ELF="${GAITLAB_AVR_FW_ELF}" GAITLAB_AVR_BRINGUP_ELF="${GAITLAB_AVR_BRINGUP_ELF}"
    GAITLAB_AVR_SIZE="${GAITLAB_AVR_SIZE_TOOL}"
    GAITLAB_FLASH_BUDGET=${GAITLAB_FLASH_BUDGET} GAITLAB_RAM_BUDGET=${GAITLAB_RAM_BUDGET})
  set_target_properties(avr_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  add_dependencies(avr_bench gaitlab_avr_firmware)
endif()
