add_executable(lightguide main.cpp run_command.cpp output_dir.cpp signals.cpp checkpoint_file.cpp compare_command.cpp compare_table.cpp variant_check.cpp mesh_command.cpp private_write.cpp progress_bar.cpp rays_command.cpp
  optimize_command.cpp optimize_spec.cpp pattern_update.cpp child_run.cpp optimize_run.cpp optimize_scalar.cpp
  optimize_scalar_outputs.cpp optimize_pattern.cpp optimize_maps.cpp optimize_combined.cpp optimize_combined_outputs.cpp
  optimize_history.cpp)
target_include_directories(lightguide PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lightguide PRIVATE lightguide_spec lightguide_analysis CLI11::CLI11 ${NLOPT_LIBRARIES})  # NLopt: optimize, scalar mode
target_compile_options(lightguide PRIVATE -Wno-array-bounds)

# `lightguide --version` names the project version and, in a git checkout, the commit built.
# The commit is read at every build into a generated header that is rewritten only when it
# changes (a new commit recompiles main.cpp alone); without git, or outside a checkout, it is
# left out.
find_package(Git QUIET)
set(lightguide_version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/lightguide_version.h)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/write_version.cmake [=[
set(commit "")
if(GIT)
  execute_process(COMMAND "${GIT}" -C "${SRC}" rev-parse --short=12 HEAD OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    set(commit "")
  endif()
endif()
set(text "#define LIGHTGUIDE_VERSION \"${VERSION}\"\n#define LIGHTGUIDE_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT text STREQUAL old)
  file(WRITE "${OUT}" "${text}")
endif()
]=])
add_custom_target(lightguide_version
  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSRC=${PROJECT_SOURCE_DIR}
          -DVERSION=${PROJECT_VERSION} -DOUT=${lightguide_version_header}
          -P ${CMAKE_CURRENT_BINARY_DIR}/write_version.cmake
  BYPRODUCTS ${lightguide_version_header}
  VERBATIM)
add_dependencies(lightguide lightguide_version)
target_include_directories(lightguide PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
