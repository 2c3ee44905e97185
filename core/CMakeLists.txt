add_library(lightguide_core
  detector.cpp
  exr_image.cpp
  fresnel.cpp
  interface.cpp
  material.cpp
  materials/absorber.cpp
  materials/dielectric.cpp
  materials/lambertian.cpp
  materials/mirror.cpp
  mesh.cpp
  path_tracer.cpp
  photon_tracer.cpp
  png_image.cpp
  sampling.cpp
  scene.cpp
  shapes.cpp
  sppm.cpp
  visible_point_grid.cpp
  checkpoint.cpp
  entrance_port.cpp
  sources/collimated_disc.cpp
  sources/lambertian_area.cpp
  sources/point.cpp
  sources/surface_emitter.cpp
)
target_include_directories(lightguide_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lightguide_core PUBLIC embree Eigen3::Eigen TBB::tbb PRIVATE OpenEXR::OpenEXR)
