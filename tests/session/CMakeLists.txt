# The training session as gaitlab train, experiment and report handle it: the session file's
# command-line overrides, and run_session() over the trainer's analytic robot model (with the
# report suite's helpers; needs gnuplot for report.html).
gaitlab_add_suite(session LIBS gaitlab_session)
target_include_directories(test_session PRIVATE ${PROJECT_SOURCE_DIR}/tests/report ${PROJECT_SOURCE_DIR}/tests/trainer)
