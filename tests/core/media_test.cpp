// Media tracking: which solids enclose a point, and how the scene validates solids.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/scene.h"
#include "core/shapes.h"

namespace lg {
namespace {

struct nested_boxes {
  scene s;
  int glass = -1, water = -1;
  int outer = -1, inner = -1;  // media indices
  nested_boxes() {
    glass = s.add_material("glass", make_dielectric(1.5, 0.0));
    water = s.add_material("water", make_dielectric(1.33, 0.0));
    s.add_object({"outer", make_box(vec3::Zero(), vec3(10.0, 10.0, 10.0)), {glass}, glass});
    outer = int(s.media().size()) - 1;
    // The inner box given inside out: the scene must orient it outward itself.
    triangle_mesh m = make_box(vec3(1.0, 0.5, -0.5), vec3(4.0, 3.0, 2.0));
    flip_orientation(m);
    s.add_object({"inner", m, {water}, water});
    inner = int(s.media().size()) - 1;
    s.add_source(make_point_source(1.0, vec3(1.0, 0.5, -0.5)));  // inside both
    s.add_source(make_point_source(1.0, vec3(-4.0, 4.0, 4.0)));  // inside outer only
    s.add_source(make_point_source(1.0, vec3(20.0, 0.0, 0.0)));  // outside
    s.commit();
  }
};

TEST(media, touching_solids_are_both_counted_where_their_faces_coincide) {
  // Boxes at z 0..10 and 10..20 share the face z = 10: a parity ray leaving the lower box
  // through it enters the upper one, and must count both crossings.
  scene s;
  const int glass = s.add_material("glass", make_dielectric(1.5, 0.0));
  s.add_object({"lower", make_box(vec3(0, 0, 5), vec3(10, 10, 10)), {glass}, glass});
  s.add_object({"upper", make_box(vec3(0, 0, 15), vec3(10, 10, 10)), {glass}, glass});
  s.add_source(make_point_source(1.0, vec3(1, -2, 7)));
  s.commit();
  ASSERT_TRUE(s.solids_may_touch());
  for (const vec3& p : {vec3(1, -2, 7), vec3(-3, 4, 2), vec3(0.5, 0.5, 9.5)}) {
    const media_stack m = s.media_at(p);
    ASSERT_EQ(m.size, 1) << p.transpose();
    EXPECT_EQ(m.top(), 0) << p.transpose();
  }
  for (const vec3& p : {vec3(1, -2, 13), vec3(-3, 4, 19)}) {
    const media_stack m = s.media_at(p);
    ASSERT_EQ(m.size, 1) << p.transpose();
    EXPECT_EQ(m.top(), 1) << p.transpose();
  }
  EXPECT_EQ(s.media_at(vec3(1, -2, 25)).size, 0);
  EXPECT_EQ(s.source_media(0).top(), 0);
}

TEST(media, nested_boxes_innermost_on_top) {
  nested_boxes n;
  ASSERT_EQ(n.s.media().size(), 2u);
  EXPECT_EQ(n.s.media()[n.inner].ior, 1.33);
  EXPECT_EQ(n.s.media()[n.inner].name, "inner");
  EXPECT_GT(signed_volume(n.s.objects()[1].mesh), 0.0);  // re-oriented outward

  const media_stack both = n.s.media_at(vec3(1.2, 0.7, -0.4));
  ASSERT_EQ(both.size, 2);
  EXPECT_EQ(both.ids[0], n.outer);
  EXPECT_EQ(both.ids[1], n.inner);
  EXPECT_EQ(both.top(), n.inner);

  const media_stack outer_only = n.s.media_at(vec3(-4.0, -4.0, 4.5));
  ASSERT_EQ(outer_only.size, 1);
  EXPECT_EQ(outer_only.top(), n.outer);

  for (const vec3& p : {vec3(6.0, 0.0, 0.0), vec3(0.0, -5.5, 0.0), vec3(100.0, 100.0, -100.0)}) {
    const media_stack none = n.s.media_at(p);
    EXPECT_EQ(none.size, 0) << p.transpose();
    EXPECT_EQ(none.top(), -1);
  }

  // Sources are resolved at commit.
  EXPECT_EQ(n.s.source_media(0).size, 2);
  EXPECT_EQ(n.s.source_media(0).top(), n.inner);
  EXPECT_EQ(n.s.source_media(1).size, 1);
  EXPECT_EQ(n.s.source_media(1).top(), n.outer);
  EXPECT_EQ(n.s.source_media(2).size, 0);
}

TEST(media, sampled_points_agree_with_box_membership) {
  // Points on a lattice offset from every face: the parity cast must agree with geometry.
  nested_boxes n;
  int checked = 0;
  for (double x = -7.9; x < 8.0; x += 0.61)
    for (double y = -7.9; y < 8.0; y += 0.67)
      for (double z = -7.9; z < 8.0; z += 0.73) {
        const vec3 p(x, y, z);
        const bool in_outer = p.cwiseAbs().maxCoeff() < 5.0;
        const vec3 q = (p - vec3(1.0, 0.5, -0.5)).cwiseAbs();
        const bool in_inner = q.x() < 2.0 && q.y() < 1.5 && q.z() < 1.0;
        const media_stack m = n.s.media_at(p);
        ASSERT_EQ(m.size, int(in_outer) + int(in_inner)) << p.transpose();
        if (in_inner) {
          ASSERT_EQ(m.top(), n.inner);
        } else if (in_outer) {
          ASSERT_EQ(m.top(), n.outer);
        }
        ++checked;
      }
  EXPECT_GT(checked, 10000);
}

TEST(media, points_on_the_axis_and_diagonals_of_a_square_rod) {
  // From such points a ray along the (1, 1, 1) diagonal meets the rod's edges exactly.
  scene s;
  const int glass = s.add_material("glass", make_dielectric(1.49, 0.0));
  s.add_object({"rod", make_box(vec3::Zero(), vec3(2.0, 2.0, 100.0)), {glass}, glass});
  s.add_source(make_point_source(1.0, vec3(0.0, 0.0, -40.0)));
  s.commit();
  EXPECT_EQ(s.source_media(0).size, 1);
  for (double z = -49.5; z < 50.0; z += 0.5)
    for (double t : {0.0, 0.25, -0.5, 0.9}) {
      EXPECT_EQ(s.media_at(vec3(t, t, z)).size, 1) << t << " " << z;
      EXPECT_EQ(s.media_at(vec3(t, -t, z)).size, 1) << t << " " << z;
      EXPECT_EQ(s.media_at(vec3(t + 2.5, t + 2.5, z)).size, 0) << t << " " << z;
    }
}

TEST(media, stack_push_remove) {
  media_stack m;
  m.push(3);
  m.push(5);
  m.push(3);  // already inside: no duplicate
  EXPECT_EQ(m.size, 2);
  EXPECT_EQ(m.top(), 5);
  m.remove(3);
  EXPECT_EQ(m.size, 1);
  EXPECT_EQ(m.top(), 5);
  m.remove(5);
  EXPECT_EQ(m.top(), -1);
}

TEST(scene_validation, rejects_open_solids_and_misused_dielectrics) {
  scene s;
  const int glass = s.add_material("glass", make_dielectric(1.5, 0.0));
  const int black = s.add_material("black", make_absorber());
  EXPECT_EQ(s.find_material("black"), black);
  EXPECT_EQ(s.find_material("nope"), -1);

  triangle_mesh open = make_box(vec3::Zero(), vec3(1.0, 1.0, 1.0));
  open.triangles.pop_back();
  open.face_role.pop_back();
  EXPECT_THROW(s.add_object({"open", open, {glass}, glass}), std::invalid_argument);
  // A dielectric surface without a medium inside, a non-dielectric medium, a missing material.
  const triangle_mesh box = make_box(vec3::Zero(), vec3(1.0, 1.0, 1.0));
  EXPECT_THROW(s.add_object({"a", box, {glass}, -1}), std::invalid_argument);
  EXPECT_THROW(s.add_object({"b", box, {black}, black}), std::invalid_argument);
  EXPECT_THROW(s.add_object({"c", box, {}, -1}), std::invalid_argument);
  EXPECT_THROW(s.add_object({"d", box, {7}, -1}), std::invalid_argument);
  // An open non-solid surface (a mirror sheet) is fine.
  EXPECT_NO_THROW(s.add_object({"sheet", open, {black}, -1}));
  EXPECT_TRUE(s.media().empty());
}

}  // namespace
}  // namespace lg
