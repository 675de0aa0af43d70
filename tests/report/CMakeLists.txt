# The session report, the experiment comparison, the payload robustness re-scoring and the
# shared session run, all against journals made by the trainer's analytic robot model
# (trainer::AnalyticRobot). Needs gnuplot (gnuplot-nox) for the plots.
gaitlab_add_suite(report LIBS gaitlab_report)
