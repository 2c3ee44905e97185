# Throughput benchmarks (not registered with CTest: they measure, they do not check).
add_executable(lightguide_bench photon_throughput.cpp)
target_link_libraries(lightguide_bench PRIVATE lightguide_core benchmark::benchmark)

# Equal-time MSE of SPPM (cone gathering on/off) and a path tracer on a light-guide view.
add_executable(lightguide_luminance_bench luminance_methods.cpp)
target_link_libraries(lightguide_luminance_bench PRIVATE lightguide_spec)
target_compile_definitions(lightguide_luminance_bench PRIVATE
  LIGHTGUIDE_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
target_compile_options(lightguide_luminance_bench PRIVATE -Wno-array-bounds)
