# Test suites, one folder per component.
add_subdirectory(core)

# --- Room for the other components' suites ----------------------------------------------------
# Each is added once its folder has a CMakeLists.txt, so the suites can land independently.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lightguide/CMakeLists.txt)
  add_subdirectory(lightguide)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
