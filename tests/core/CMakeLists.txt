add_executable(core_tests
  stats.cpp
  sampling_test.cpp
  sampler_test.cpp
  path_tracer_test.cpp
  sppm_test.cpp
  source_test.cpp
  photon_paths_test.cpp
  fresnel_test.cpp
  mesh_test.cpp
  media_test.cpp
  transport_test.cpp
  cylinder_detector_test.cpp
  entrance_port_test.cpp
  determinism_test.cpp
  error_honesty_test.cpp
  auto_method_test.cpp
  camera_test.cpp
  lens_guiding_test.cpp
  replicate_stats_test.cpp
  kernel_estimate_test.cpp
  run_control_test.cpp
  input_file_test.cpp
)
target_link_libraries(core_tests PRIVATE lightguide_core GTest::gtest_main)

include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
target_sources(core_tests PRIVATE far_field_test.cpp)
target_sources(core_tests PRIVATE ies_source_test.cpp)
target_sources(core_tests PRIVATE angular_receiver_test.cpp)
target_sources(core_tests PRIVATE ray_file_test.cpp)
target_sources(core_tests PRIVATE cone_etendue_test.cpp)
target_sources(core_tests PRIVATE file_hardening_test.cpp)
