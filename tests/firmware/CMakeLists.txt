# The firmware, one place per module: each firmware/core module's pure functions (test_<module>.cpp,
# against their float/double definitions where the firmware computes in integers), and gl::Firmware
# itself (command handler, state machine, retransmissions, safety, the protocol document's rules)
# run on the emulator's host HAL in stepped time, driven through the real protocol.
gaitlab_add_suite(firmware LIBS gaitlab_emu gaitlab_fw_core gaitlab_protocol)
# The frame comparison of the protocol suite's frame_helpers.h.
target_include_directories(test_firmware PRIVATE ${PROJECT_SOURCE_DIR}/tests/protocol)
