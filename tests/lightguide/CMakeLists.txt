include(GoogleTest)
add_executable(lightguide_tests
  spec_test.cpp
  generator_geometry_test.cpp
  generator_spec_test.cpp
  hollow_tube_transmission_test.cpp
  parabolic_collimation_test.cpp
  perforated_extraction_test.cpp
  prism_pipe_acceptance_test.cpp
  perforated_scale_test.cpp
  robustness_test.cpp
  fuzz_regressions_test.cpp
  input_hardening_test.cpp
)
target_include_directories(lightguide_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lightguide_tests PRIVATE lightguide_spec GTest::gtest_main)
target_compile_definitions(lightguide_tests PRIVATE
  LIGHTGUIDE_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions"
  LIGHTGUIDE_FUZZ_MESH_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")
target_compile_options(lightguide_tests PRIVATE -Wno-array-bounds)
gtest_discover_tests(lightguide_tests DISCOVERY_TIMEOUT 60)
target_sources(lightguide_tests PRIVATE zone_density_test.cpp)
target_sources(lightguide_tests PRIVATE parabolic_beam_test.cpp)
target_sources(lightguide_tests PRIVATE ies_spec_test.cpp)
target_sources(lightguide_tests PRIVATE printed_dots_test.cpp)
target_sources(lightguide_tests PRIVATE ray_file_spec_test.cpp)
target_sources(lightguide_tests PRIVATE coincident_detector_test.cpp surface_receiver_test.cpp ledger_places_test.cpp
  forward_luminance_test.cpp path_filter_test.cpp)
target_compile_definitions(lightguide_tests PRIVATE LIGHTGUIDE_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
target_sources(lightguide_tests PRIVATE file_limits_test.cpp)
target_link_libraries(lightguide_tests PRIVATE lightguide_analysis)
