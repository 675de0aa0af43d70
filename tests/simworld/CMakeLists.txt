# The sim world end to end: gl::link::Client over the in-process wire in lock-step time (the pty
# in the free-running tests), emulated firmware, twin, camera, tracker.
gaitlab_add_suite(simworld LIBS gaitlab_simworld gaitlab_rig gaitlab_session gaitlab_link gaitlab_trainer gaitlab_config)
