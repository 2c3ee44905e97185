// libFuzzer target: bytes -> a mesh file (extension from LIGHTGUIDE_FUZZ_MESH_EXT: stl covers
// ASCII and binary STL, obj, off) -> read_mesh_file, then the checks a mesh used as a solid gets
// (check_closed, check_solid_mesh). A clean rejection is a mesh_io_error or an error message;
// anything else (another exception, a sanitizer report, a hang) is a finding.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/mesh.h"
#include "lightguide/mesh_cgal.h"
#include "lightguide/mesh_io.h"

// The readers take a path (CGAL picks the format by extension): one scratch file per process.
static const std::string& scratch_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("lightguide_fuzz_" + std::to_string(getpid()) + "." + LIGHTGUIDE_FUZZ_MESH_EXT))
          .string();
  return path;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(scratch_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  lg::triangle_mesh m;
  try {
    m = lg::read_mesh_file(scratch_path());
  } catch (const lg::mesh_io_error&) {
    return 0;
  }
  (void)lg::check_closed(m);
  (void)lg::check_solid_mesh(m);
  (void)lg::signed_volume(m);
  return 0;
}
