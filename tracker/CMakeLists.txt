# The tracker never links the renderer or the scenarios and never reads gt/.
sfsat_add_module(tracker DEPS sfsat_core Ceres::ceres opencv_imgproc)
