# The training session as gaitlab train and experiment handle it: the session file's
# command-line overrides.
gaitlab_add_suite(session LIBS gaitlab_session)
