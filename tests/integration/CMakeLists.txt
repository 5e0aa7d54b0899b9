dsaa_test(test_integration_radar_chain SOURCES test_radar_chain.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_core TIMEOUT 240 LABELS integration)

# The whole system on a short chase (issue 8): needs every service, the launcher and the report.
dsaa_test(test_integration_full_system SOURCES test_full_system.cpp
  DEPS dsaa_test_support dsaa_runtime yaml-cpp TIMEOUT 400 LABELS integration multiprocess)
if(TARGET test_integration_full_system)
  add_dependencies(test_integration_full_system dsaa-launch dsaa-report recorder gcs_gateway radar navigation fusion
                   avoidance eo_detection camera scene_projector radar_sim scenario)
  # The scene projector serves the cameras on fixed loopback addresses (127.0.0.11-14).
  # RUN_SERIAL: the whole system on 2 cores must not share them with other multi-process tests
  # (a starved renderer delivers frames older than eo_detection.max_frame_age_s: NO_FRESH_FRAME).
  set_tests_properties(test_integration_full_system PROPERTIES RESOURCE_LOCK gige_loopback RUN_SERIAL TRUE)
endif()

# A killed service is reported dead by the ground link (issue 14): gcs_gateway and navigation.
dsaa_test(test_integration_gcs_dead_service SOURCES test_gcs_dead_service.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_mavlink TIMEOUT 240 LABELS integration multiprocess)
if(TARGET test_integration_gcs_dead_service)
  add_dependencies(test_integration_gcs_dead_service gcs_gateway navigation)
endif()

# Fault injection (issue 14): kill -9 and restart of radar, navigation, fusion and the recorder,
# a stalled radar link, on the RTT chain; detection and recovery times (docs/reliability.md).
dsaa_test(test_integration_faults SOURCES test_faults.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_recording TIMEOUT 300 LABELS integration multiprocess)
if(TARGET test_integration_faults)
  add_dependencies(test_integration_faults recorder navigation fusion avoidance radar radar_sim scenario)
endif()

# Issue 16: the same encounter through dsaa-batch and through the services (recorded, scored by
# dsaa-report): the two runners agree within the stated tolerances. The whole system: RUN_SERIAL.
dsaa_test(test_integration_batch_parity SOURCES test_batch_parity.cpp
  DEPS dsaa_test_support dsaa_runtime yaml-cpp TIMEOUT 600 LABELS integration multiprocess)
if(TARGET test_integration_batch_parity)
  add_dependencies(test_integration_batch_parity dsaa-batch dsaa-launch dsaa-report recorder gcs_gateway radar navigation
                   fusion avoidance eo_detection camera scene_projector radar_sim scenario)
  set_tests_properties(test_integration_batch_parity PROPERTIES RESOURCE_LOCK gige_loopback RUN_SERIAL TRUE)
endif()

# Issue 16, per-core parity: the service path and the batch path fed the same inputs
# (docs/testing.md, "Per-core parity"). Each starts one service and feeds it over DDS.
dsaa_test(test_integration_avoidance_parity SOURCES test_avoidance_parity.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_sensor_convert dsaa_pipeline TIMEOUT 300 LABELS integration multiprocess)
if(TARGET test_integration_avoidance_parity)
  add_dependencies(test_integration_avoidance_parity avoidance)
endif()
dsaa_test(test_integration_radar_sim_parity SOURCES test_radar_sim_parity.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_truth_convert dsaa_pipeline TIMEOUT 300 LABELS integration multiprocess)
if(TARGET test_integration_radar_sim_parity)
  add_dependencies(test_integration_radar_sim_parity radar_sim)
endif()
dsaa_test(test_integration_fusion_parity SOURCES test_fusion_parity.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_sensor_convert dsaa_pipeline TIMEOUT 300 LABELS integration multiprocess)
if(TARGET test_integration_fusion_parity)
  add_dependencies(test_integration_fusion_parity fusion)
endif()
dsaa_test(test_integration_scene_projector_parity SOURCES test_scene_projector_parity.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_truth_convert dsaa_camera_settings dsaa_gige dsaa_pipeline TIMEOUT 400
  LABELS integration multiprocess)
if(TARGET test_integration_scene_projector_parity)
  add_dependencies(test_integration_scene_projector_parity scene_projector)
  # The projector serves the pan camera on its fixed loopback address (127.0.0.11).
  set_tests_properties(test_integration_scene_projector_parity PROPERTIES RESOURCE_LOCK gige_loopback)
endif()
