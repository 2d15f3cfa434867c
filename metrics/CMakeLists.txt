sfsat_add_library(metrics DIRS metrics DEPS sfsat_core sfsat_ground_truth Ceres::ceres)
