add_library(lightguide_core
  coincident_mask.cpp
  cone_etendue.cpp
  detector.cpp
  exr_image.cpp
  face_attachments.cpp
  input_file.cpp
  memory_budget.cpp
  fresnel.cpp
  interface.cpp
  material.cpp
  materials/absorber.cpp
  materials/dielectric.cpp
  materials/lambertian.cpp
  materials/mirror.cpp
  mesh.cpp
  integrator.cpp
  integrators/forward.cpp
  integrators/merging.cpp
  integrators/merging_eye.cpp
  integrators/path.cpp
  kernel_estimate.cpp
  path_filter.cpp
  path_sampler.cpp
  primary_guide.cpp
  receiver_layout.cpp
  replicate_stats.cpp
  solver_settings.cpp
  surface_regions.cpp
  photon_paths.cpp
  photon_tracer.cpp
  png_image.cpp
  sampler.cpp
  sampling.cpp
  scene.cpp
  shapes.cpp
  visible_point_grid.cpp
  checkpoint.cpp
  entrance_port.cpp
  sources/collimated_disc.cpp
  sources/lambertian_area.cpp
  sources/point.cpp
  sources/surface_emitter.cpp
)
target_include_directories(lightguide_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(PNG REQUIRED)  # libpng: the PNG maps and camera images
target_link_libraries(lightguide_core PUBLIC embree Eigen3::Eigen TBB::tbb PRIVATE OpenEXR::OpenEXR PNG::PNG)
target_sources(lightguide_core PRIVATE far_field.cpp photometric_file.cpp text_lines.cpp)
target_sources(lightguide_core PRIVATE photometric_distribution.cpp sources/photometric.cpp)
target_sources(lightguide_core PRIVATE ray_file.cpp ray_file_text.cpp ray_file_binary.cpp sources/ray_file.cpp)
