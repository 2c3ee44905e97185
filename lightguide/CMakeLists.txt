add_library(lightguide_spec
  design.cpp
  generators/generated_objects.cpp
  generators/hollow_mirror_tube.cpp
  generators/parabolic_reflector.cpp
  generators/perforated_solid_guide.cpp
  generators/prism_film_pipe.cpp
  mesh_cgal.cpp
  mesh_io.cpp
  path_filter_spec.cpp
  scene_checks.cpp
  scene_obj.cpp
  spec_detectors.cpp
  spec_geometry.cpp
  spec_materials.cpp
  spec_node.cpp
  spec_parse.cpp
  spec_sources.cpp
  variants.cpp
)
target_include_directories(lightguide_spec PUBLIC ${PROJECT_SOURCE_DIR})
# GCC 12 reports false -Warray-bounds positives inside nlohmann::json and std::map.
target_compile_options(lightguide_spec PRIVATE -Wno-array-bounds)
include(CGAL_TBB_support)  # CGAL::TBB_support: parallel self-intersection tests
target_link_libraries(lightguide_spec PUBLIC lightguide_core nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL CGAL::TBB_support)
target_sources(lightguide_spec PRIVATE generators/pattern_positions.cpp generators/printed_dots.cpp)
