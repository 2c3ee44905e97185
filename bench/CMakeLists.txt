# Throughput benchmarks (not registered with CTest: they measure, they do not check).
add_executable(lightguide_bench photon_throughput.cpp)
target_link_libraries(lightguide_bench PRIVATE lightguide_core benchmark::benchmark)
