# The firmware's command handler and state machine (gl::Firmware), run on the emulator's host
# HAL in stepped time, driven through the real protocol.
gaitlab_add_suite(firmware LIBS gaitlab_emu gaitlab_fw_core gaitlab_protocol)
