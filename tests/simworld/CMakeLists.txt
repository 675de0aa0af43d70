# The sim world end to end: gl::link::Client over the pty, emulated firmware, twin, camera, tracker.
gaitlab_add_suite(simworld SERIAL LIBS gaitlab_simworld gaitlab_rig gaitlab_link gaitlab_trainer gaitlab_config)
