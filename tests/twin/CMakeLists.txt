# gaitlab_twin brings the firmware core's archive and headers (without its -fno-exceptions).
gaitlab_add_suite(twin LIBS gaitlab_twin)
