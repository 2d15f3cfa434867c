sfsat_add_module(core DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
                 nlohmann_json::nlohmann_json yaml-cpp::yaml-cpp Threads::Threads)
