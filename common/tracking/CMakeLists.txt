dsaa_library(dsaa_tracking
  SOURCES src/motion_model.cpp src/nav_history.cpp src/measurement_model.cpp src/ekf.cpp
          src/assignment.cpp src/track_filter.cpp src/validation.cpp src/tracker_config.cpp
          src/tracker.cpp src/metrics.cpp
  DEPS dsaa_core dsaa_config Eigen3::Eigen)
