gaitlab_add_suite(config LIBS gaitlab_config)
