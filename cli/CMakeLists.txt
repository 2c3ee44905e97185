add_executable(lightguide main.cpp run_command.cpp output_dir.cpp signals.cpp checkpoint_file.cpp compare_command.cpp variant_check.cpp mesh_command.cpp progress_bar.cpp)
target_include_directories(lightguide PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lightguide PRIVATE lightguide_spec lightguide_analysis CLI11::CLI11)
target_compile_options(lightguide PRIVATE -Wno-array-bounds)
