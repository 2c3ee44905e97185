// Issue 11, items 16-18: inputs that blocked, exhausted memory or gave unclear messages, and
// area sources that a surface passes through (their light started on the wrong side, 3.3 %
// too much efficiency, without a word).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "lightguide/design.h"
#include "lightguide/mesh_io.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("lightguide_hardening_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string mesh_error(const std::string& path) {
  try {
    read_mesh_file(path);
  } catch (const mesh_io_error& e) {
    return e.what();
  }
  return "";
}

// A spec with one mesh entry (file, extra keys) or geometry entry text, loaded from text.
std::string spec_with(const std::string& geometry_entry, design* out = nullptr,
                      const std::string& sources =
                          R"([{"type": "point", "flux_lm": 10, "position": [0, 0, -5]}])") {
  const std::string text = R"({"name": "t",
  "materials": {"pmma": {"type": "dielectric", "ior": 1.49},
                "silver": {"type": "mirror", "reflectance": 0.95}},
  "geometry": [)" + geometry_entry + R"(],
  "sources": )" + sources + R"(,
  "solver": {"method": "forward", "photons": 1000}})";
  try {
    design d = load_design_from_text(text, "spec.json", scratch().string());
    if (out) *out = std::move(d);
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

const char* tet_obj = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

// ---- item 16: only regular files, within a size limit

TEST(input_hardening, spec_fifo_and_symlink_loop_are_spec_errors) {
  const fs::path fifo = scratch() / "fifo.json";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_design(fifo.string());
    FAIL() << "a FIFO spec loaded";
  } catch (const spec_error& e) {
    EXPECT_EQ(std::string(e.what()), fifo.string() + ": is not a regular file (a FIFO)");
  }
  const fs::path loop = scratch() / "loop.json";
  fs::remove(loop);
  fs::create_symlink(loop, loop);
  try {
    load_design(loop.string());
    FAIL() << "a symlink loop loaded";
  } catch (const spec_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(loop.string() + ": too many levels of symbolic links", 0), 0u)
        << e.what();
  }
  fs::remove(fifo);
  fs::remove(loop);
}

TEST(input_hardening, mesh_fifo_device_and_symlink_loop_name_the_pointer) {
  const fs::path fifo = scratch() / "fifo.obj";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(spec_with(R"({"id": "m", "type": "mesh", "material": "silver", "file": "fifo.obj"})"),
            "spec.json: /geometry/0/file: " + fifo.string() + ": is not a regular file (a FIFO)");
  EXPECT_EQ(spec_with(R"({"id": "m", "type": "mesh", "material": "silver", "file": "/dev/zero"})"),
            "spec.json: /geometry/0/file: /dev/zero: is not a regular file (a character device)");
  const fs::path loop = scratch() / "loop.stl";
  fs::remove(loop);
  fs::create_symlink(loop, loop);
  const std::string e =
      spec_with(R"({"id": "m", "type": "mesh", "material": "silver", "file": "loop.stl"})");
  EXPECT_EQ(e.rfind("spec.json: /geometry/0/file: " + loop.string() +
                        ": too many levels of symbolic links", 0), 0u) << e;
  fs::remove(fifo);
  fs::remove(loop);
}

TEST(input_hardening, huge_mesh_file_is_refused_by_size) {
  const std::string p = write("huge.stl", "");
  fs::resize_file(p, (2ull << 30) + 1);  // sparse
  EXPECT_EQ(mesh_error(p), p + ": is 2147483649 bytes (2.1 GB); a mesh file may be at most 1 GiB");
  fs::remove(p);
}

TEST(input_hardening, header_counts_beyond_the_file_are_mesh_errors) {
  const std::string off = write("claims.off", "OFF\n# many\n2000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(mesh_error(off), off + ":3: the header claims 2000000000 vertices and 1 faces; a file "
                                   "of 52 bytes cannot hold them");
  // Binary OFF: big-endian counts after the header line.
  const std::string bin = write("claims_binary.off",
                                std::string("OFF BINARY\n\x77\x35\x94\x00\0\0\0\1\0\0\0\0", 23) +
                                    std::string(40, '\0'));
  EXPECT_EQ(mesh_error(bin), bin + ":1: the header claims 2000000000 vertices and 1 faces; a file "
                                   "of 63 bytes cannot hold them");
  const std::string ply = write("claims.ply",
                                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 2000000000\n"
                                "property list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string e = mesh_error(ply);
  EXPECT_EQ(e.rfind(ply + ":7: the header declares 2000000000 elements here", 0), 0u) << e;
  // Honest headers still read (CGAL's readers, through the checked bytes).
  const std::string good_off = write("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh_file(good_off).triangles.size(), 1u);
  const std::string good_ply = write("tri.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\n"
                                     "property list uchar int vertex_indices\nend_header\n"
                                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh_file(good_ply).triangles.size(), 1u);
}

// ---- item 17: clearer messages

TEST(input_hardening, obj_indices_out_of_range_name_line_and_index) {
  const std::string head = "v 0 0 0\nv 10 0 0\nv 0 10 0\n";
  const std::pair<const char*, const char*> cases[] = {
      {"f 1 2 1e20\n", "index 1e20 out of range (the file has 3 vertices)"},
      {"f 1 2 4\n", "index 4 out of range (the file has 3 vertices)"},
      {"f 0 1 2\n", "index 0 out of range (the file has 3 vertices)"},
      {"f 1 2 -4\n", "index -4 out of range (the file has 3 vertices)"},
      {"f 1/1 2/2 99999999999999999999999/3\n",
       "index 99999999999999999999999 out of range (the file has 3 vertices)"},
      {"f 1 2 x\n", "'x' is not a vertex index"},
      {"f 1 2\n", "a face needs at least 3 vertices, this one has 2"},
  };
  for (const auto& [face, message] : cases) {
    const std::string p = write("bad.obj", head + "# faces\n" + face);
    EXPECT_EQ(mesh_error(p), p + ":5: " + message);
  }
  // Relative, texture/normal and forward references are fine.
  const std::string ok = write("ok.obj", "f 1/1/1 2//2 3\nv 0 0 0\nv 10 0 0\nv 0 10 0\nf -3 -2 -1\n");
  EXPECT_EQ(read_mesh_file(ok).triangles.size(), 2u);
}

TEST(input_hardening, mesh_scale_is_bounded_on_scale) {
  write("tet.obj", tet_obj);
  EXPECT_EQ(spec_with(R"({"id": "m", "type": "mesh", "material": "pmma", "file": "tet.obj", "scale": 1e300})"),
            "spec.json: /geometry/0/scale: puts vertices 1e+301 mm from the origin (at most 1e+06 mm)");
  EXPECT_EQ(spec_with(R"({"id": "m", "type": "mesh", "material": "pmma", "file": "tet.obj", "scale": 1e-300})"),
            "spec.json: /geometry/0/scale: makes the mesh 1e-299 mm across (at least 1e-06 mm)");
  EXPECT_EQ(spec_with(R"({"id": "m", "type": "mesh", "material": "pmma", "file": "tet.obj", "scale": 1000})"), "");
}

TEST(input_hardening, tiny_bend_step_is_blamed_on_bend_step) {
  const std::string e = spec_with(
      R"({"id": "p", "type": "hollow_mirror_tube", "material": "silver", "radius": 10,
          "bend_step_deg": 1e-9, "path": [{"bend": {"radius": 50, "angle_deg": 90}}]})");
  EXPECT_EQ(e.rfind("spec.json: /geometry/0/bend_step_deg: would make about", 0), 0u) << e;
  // Too many segments at the default step stays the segments' fault.
  const std::string s = spec_with(
      R"({"id": "p", "type": "hollow_mirror_tube", "material": "silver", "radius": 10,
          "segments": 100000, "path": [{"bend": {"radius": 50, "angle_deg": 359}}]})");
  EXPECT_EQ(s.rfind("spec.json: /geometry/0/segments: would make about", 0), 0u) << s;
}

TEST(input_hardening, duplicate_json_keys_are_errors_with_both_places) {
  const std::string text = "{\"name\": \"t\",\n \"geometry\": [{\"id\": \"a\",\n   \"id\": \"b\"}]}";
  try {
    parse_spec_text(text, "spec.json");
    FAIL() << "duplicate key accepted";
  } catch (const spec_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "spec.json:3:4: duplicate key \"id\" at /geometry/0/id (first at line 2, column 16)\n"
              "     \"id\": \"b\"}]}\n     ^");
  }
  // Escapes are decoded ("\u0061" is "a"); equal keys in different objects are fine.
  EXPECT_THROW(parse_spec_text(R"({"a": 1, "\u0061": 2})", "spec.json"), spec_error);
  EXPECT_NO_THROW(parse_spec_text(R"({"a": {"a": 1}, "b": [{"a": 1}, {"a": 2}], "c": "a"})", "spec.json"));
}

// ---- item 18: area sources crossing a surface

std::vector<std::string> warnings_of(const std::string& source) {
  design d;
  const std::string e = spec_with(
      R"({"id": "guide", "type": "box", "material": "pmma", "center": [0, 0, 50], "size": [20, 20, 100]})",
      &d, "[" + source + "]");
  EXPECT_EQ(e, "");
  return d.warnings;
}

TEST(input_hardening, tilted_area_source_partly_inside_a_solid_warns) {
  // Tilted 45 degrees about x at the entrance face z = 0: half of the disc is inside the guide.
  const auto w = warnings_of(
      R"({"type": "lambertian_disc", "flux_lm": 10, "center": [0, 0, 0], "normal": [0, 0.7071, 0.7071], "radius": 5})");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("source 0 (/sources/0, lambertian_disc[", 0), 0u) << w[0];
  EXPECT_NE(w[0].find(") crosses the surface of 'guide' (surface, face "), std::string::npos) << w[0];
  const auto r = warnings_of(
      R"({"type": "lambertian_rect", "flux_lm": 10, "center": [0, 0, 1], "normal": [0, 0.6, 0.8], "size": [4, 8]})");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NE(r[0].find("crosses the surface of 'guide'"), std::string::npos) << r[0];
}

TEST(input_hardening, area_source_clear_of_or_flush_with_a_surface_does_not_warn) {
  // The same disc wholly outside, and discs in the entrance plane (within the face, and larger
  // than it, where the side walls only touch its plane).
  for (const char* src : {
           R"({"type": "lambertian_disc", "flux_lm": 10, "center": [0, 0, -5], "normal": [0, 0.7071, 0.7071], "radius": 5})",
           R"({"type": "lambertian_disc", "flux_lm": 10, "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 5})",
           R"({"type": "lambertian_disc", "flux_lm": 10, "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 30})",
           R"({"type": "lambertian_rect", "flux_lm": 10, "center": [0, 0, -0.5], "normal": [0, 0, 1], "size": [20, 20]})",
           R"({"type": "lambertian_disc", "flux_lm": 10, "center": [0, 0, 50], "normal": [0, 0, 1], "radius": 2})",
       })
    EXPECT_EQ(warnings_of(src), std::vector<std::string>()) << src;
}

// Our own OFF reader: colours (even absurd ones) are ignored, indices are checked, binary OFF
// is refused with a clear message, and header counts must match the lines that follow.
TEST(input_hardening, off_reader_checks_indices_and_ignores_colours) {
  const std::string coff = write("colour.off", "COFF\n3 1 0\n0 0 0 65025 0 0 255\n1 0 0 0 255 0 255\n"
                                               "0 1 0 0 0 255 255\n3 0 1 2 65025 9 9\n");
  const triangle_mesh m = read_mesh_file(coff);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.positions.size(), 3u);
  const std::string bad = write("bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_EQ(mesh_error(bad), bad + ":6: index 3 out of range (the file has 3 vertices, counted from 0)");
  const std::string bin = write("small_binary.off", std::string("OFF BINARY\n\0\0\0\3\0\0\0\1\0\0\0\0", 23) +
                                                        std::string(60, '\0'));
  EXPECT_EQ(mesh_error(bin), bin + ":1: binary OFF is not read: write ASCII OFF, STL, OBJ or PLY");
  const std::string short_file = write("short.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(mesh_error(short_file), short_file + ":6: the header promises 2 faces, the file ends after 1");
  const std::string nan = write("nan.off", "OFF\n3 1 0\n0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(mesh_error(nan), nan + ":3: coordinate 'nan' is not a finite number");
}

}  // namespace
}  // namespace lg
