include(GoogleTest)
add_executable(cli_tests cli_run.cpp cli_test.cpp mesh_command_test.cpp uniformity_cli_test.cpp
  resume_test.cpp hardening_test.cpp warnings_test.cpp uniformity_seeds_test.cpp golden_test.cpp report_browser_test.cpp outputs_test.cpp
  compare_hardening_test.cpp hardening_numbers_test.cpp command_line_test.cpp output_files_test.cpp rays_command_test.cpp readme_start_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/core/stats.cpp)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # to decode Chromium's PNG screenshots
target_link_libraries(cli_tests PRIVATE lightguide_analysis nlohmann_json::nlohmann_json Eigen3::Eigen ZLIB::ZLIB
  OpenEXR::OpenEXR GTest::gtest_main)  # OpenEXR: to read the EXR outputs back
target_compile_definitions(cli_tests PRIVATE
  LIGHTGUIDE_EXE="$<TARGET_FILE:lightguide>"
  LIGHTGUIDE_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  LIGHTGUIDE_GOLDEN="${PROJECT_SOURCE_DIR}/tests/golden")
target_compile_options(cli_tests PRIVATE -Wno-array-bounds)
add_dependencies(cli_tests lightguide)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# compare: the printed table fitted to the terminal, the sweep map and small multiples
target_sources(cli_tests PRIVATE compare_layout_test.cpp)
target_sources(cli_tests PRIVATE far_field_cli_test.cpp)
target_sources(cli_tests PRIVATE optimize_test.cpp ${PROJECT_SOURCE_DIR}/cli/pattern_update.cpp)
target_sources(cli_tests PRIVATE angular_cli_test.cpp)
target_sources(cli_tests PRIVATE optimize_scalar_test.cpp)
target_sources(cli_tests PRIVATE optimize_combined_test.cpp)
target_sources(cli_tests PRIVATE faults_round2_test.cpp)
