gaitlab_add_suite(vision LIBS gaitlab_vision)
