# The session report, the experiment comparison and the payload robustness re-scoring, all
# against journals made by the trainer's analytic robot model (trainer::AnalyticRobot). Needs
# gnuplot (gnuplot-nox) for the plots.
gaitlab_add_suite(report LIBS gaitlab_report)
