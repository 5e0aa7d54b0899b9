# Camera calibration (thesis 3.2.1-3.2.3): chessboard intrinsics, boresight alignment by
# Davenport's q-method, and a simulated session to check both. No DDS.
dsaa_library(dsaa_calibration
  SOURCES src/intrinsics.cpp src/boresight.cpp src/simulation.cpp src/targets.cpp
  DEPS dsaa_vision dsaa_core dsaa_config opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

dsaa_test(test_calibration_intrinsics SOURCES test/test_intrinsics.cpp DEPS dsaa_calibration TIMEOUT 300)
dsaa_test(test_calibration_boresight SOURCES test/test_boresight.cpp DEPS dsaa_calibration)
dsaa_test(test_calibration_targets SOURCES test/test_targets.cpp DEPS dsaa_calibration)
