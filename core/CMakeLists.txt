# Everything in core/ but the ground truth, which has a library of its own.
sfsat_add_library(core
  DIRS core/camera core/geometry core/image core/io core/model core/sequence core/skeleton
       core/track core/util
  DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
       yaml-cpp::yaml-cpp PkgConfig::LIBDEFLATE Threads::Threads glog::glog)
# calib3d is optional and used only by tests (camera_test compares the projection with
# cv::projectPoints); lean OpenCV installs lack it and those tests skip.
if(TARGET opencv_calib3d)
  target_link_libraries(sfsat_core PUBLIC opencv_calib3d)
  target_compile_definitions(sfsat_core PUBLIC SFSAT_HAVE_OPENCV_CALIB3D=1)
endif()

# The ground truth of a sequence (gt/): written by the renderer, read by the metrics.
# No tracker library links it (tests/layering).
sfsat_add_library(ground_truth DIRS core/ground_truth DEPS sfsat_core)
