// Mesh topology checks and the tessellated shapes' volumes and areas against closed forms.
#include <gtest/gtest.h>

#include "core/mesh.h"
#include "core/shapes.h"

namespace lg {
namespace {

// Relative tolerance for sums of a few thousand double products.
constexpr double rel = 1e-12;

TEST(mesh, box_is_closed_with_exact_volume_and_area) {
  const vec3 size(2.0, 3.0, 1000.0);
  const triangle_mesh m = make_box(vec3(5.0, -1.0, 2.0), size);
  EXPECT_EQ(check_closed(m), std::nullopt);
  EXPECT_EQ(m.triangles.size(), 12u);  // each face is two (for a rod: long thin) triangles
  EXPECT_NEAR(signed_volume(m), size.prod(), rel * size.prod());
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  EXPECT_NEAR(surface_area(m), area, rel * area);
}

class cylinder_segments : public ::testing::TestWithParam<int> {};

TEST_P(cylinder_segments, closed_with_polygon_volume_and_area) {
  const int n = GetParam();
  const double r = 1.5, len = 40.0;
  const triangle_mesh m = make_cylinder(vec3(1.0, 2.0, 3.0), vec3(1.0, 1.0, -2.0), r, len, n);
  EXPECT_EQ(check_closed(m), std::nullopt);
  EXPECT_EQ(m.roles, (std::vector<std::string>{"side", "base_cap", "top_cap"}));
  // The inscribed n-gon: area n/2 r^2 sin(2 pi / n), side 2 r sin(pi / n).
  const double polygon = 0.5 * n * r * r * std::sin(2.0 * pi / n);
  const double perimeter = 2.0 * n * r * std::sin(pi / n);
  EXPECT_NEAR(signed_volume(m), polygon * len, rel * polygon * len);
  const double area = perimeter * len + 2.0 * polygon;
  EXPECT_NEAR(surface_area(m), area, rel * area);
  // ... which converges to the round cylinder as 1 - sin(2 pi/n)/(2 pi/n) ~ (2 pi/n)^2 / 6.
  const double exact = pi * r * r * len, x = 2.0 * pi / n;
  EXPECT_NEAR(signed_volume(m) / exact, 1.0, x * x / 6.0 * 1.0001);
}

INSTANTIATE_TEST_SUITE_P(segments, cylinder_segments, ::testing::Values(3, 8, 64, 1000));

TEST(mesh, check_closed_reports_open_flipped_and_degenerate_faces) {
  triangle_mesh open = make_box(vec3::Zero(), vec3(1.0, 1.0, 1.0));
  open.triangles.pop_back();
  open.face_role.pop_back();
  const auto open_msg = check_closed(open);
  ASSERT_TRUE(open_msg.has_value());
  EXPECT_NE(open_msg->find("open"), std::string::npos) << *open_msg;

  triangle_mesh flipped = make_cylinder(vec3::Zero(), vec3::UnitZ(), 1.0, 2.0, 16);
  std::swap(flipped.triangles[5][1], flipped.triangles[5][2]);
  const auto flip_msg = check_closed(flipped);
  ASSERT_TRUE(flip_msg.has_value());
  EXPECT_NE(flip_msg->find("same direction"), std::string::npos) << *flip_msg;

  triangle_mesh degenerate = make_box(vec3::Zero(), vec3(1.0, 1.0, 1.0));
  degenerate.positions[degenerate.triangles[0][2]] =
      degenerate.positions[degenerate.triangles[0][1]];
  const auto deg_msg = check_closed(degenerate);
  ASSERT_TRUE(deg_msg.has_value());
  EXPECT_NE(deg_msg->find("degenerate"), std::string::npos) << *deg_msg;

  triangle_mesh dangling = make_box(vec3::Zero(), vec3(1.0, 1.0, 1.0));
  dangling.triangles[3][0] = 99;
  EXPECT_TRUE(check_closed(dangling).has_value());
  EXPECT_TRUE(check_closed(triangle_mesh{}).has_value());
}

TEST(mesh, flipping_negates_volume_and_append_merges_roles) {
  triangle_mesh m = make_cylinder(vec3::Zero(), vec3::UnitX(), 1.0, 3.0, 12);
  const double v = signed_volume(m);
  flip_orientation(m);
  EXPECT_NEAR(signed_volume(m), -v, rel * v);
  EXPECT_EQ(check_closed(m), std::nullopt);  // consistently flipped is still closed

  triangle_mesh a = make_cylinder(vec3::Zero(), vec3::UnitZ(), 1.0, 1.0, 6);
  const triangle_mesh b = make_box(vec3(5.0, 0.0, 0.0), vec3(1.0, 1.0, 1.0));
  const size_t faces_a = a.triangles.size();
  a.append(b);
  EXPECT_EQ(a.roles, (std::vector<std::string>{"side", "base_cap", "top_cap", "surface"}));
  EXPECT_EQ(a.face_role.back(), 3);
  EXPECT_EQ(a.triangles.size(), faces_a + b.triangles.size());
  EXPECT_EQ(check_closed(a), std::nullopt);  // two disjoint closed shells
}

TEST(mesh, rectangle_and_disc_face_their_normal) {
  const vec3 n = vec3(0.0, 1.0, 1.0).normalized();
  const triangle_mesh rect = make_rectangle(vec3(1.0, 2.0, 3.0), n, vec3::UnitX(), 4.0, 2.0);
  const triangle_mesh disc = make_disc(vec3(1.0, 2.0, 3.0), n, 2.0, 32);
  for (const triangle_mesh* m : {&rect, &disc})
    for (const auto& t : m->triangles) {
      const vec3 ng = (m->positions[t[1]] - m->positions[t[0]])
                          .cross(m->positions[t[2]] - m->positions[t[0]])
                          .normalized();
      EXPECT_NEAR(ng.dot(n), 1.0, 1e-12);
    }
  EXPECT_NEAR(surface_area(rect), 8.0, 1e-12);
  EXPECT_NEAR(surface_area(disc), 0.5 * 32 * 4.0 * std::sin(2.0 * pi / 32), 1e-12);
  // Width runs along up x normal, height along up.
  for (const vec3& p : rect.positions) {
    EXPECT_NEAR(std::abs((p - vec3(1.0, 2.0, 3.0)).dot(vec3::UnitX())), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace lg
