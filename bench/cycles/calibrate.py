"""Calibration checks of the Cycles port (bench/cycles/render_rod.py); run:
  blender -b --factory-startup -noaudio -P bench/cycles/calibrate.py -- OUT.json [SAMPLES]

1. Emission: the 20 mm emitter (Le = 100 cd/m^2 in lightguide's terms) seen straight on, every
   pixel on it. The rendered value / Le is the factor between Emission strength and radiance
   (render_rod.py assumes 1). The same emitter seen from behind must render 0 (single-sided).
2. Thin lens: a 0.5 mm-radius disc (Le = 1000) on axis at distances d = 300 and 600 mm from a camera with
   aperture radius A = 2 mm focused at s = 100 mm (fov 4 deg, 64 x 64, like rod_small_led_lens).
   Geometric optics: the blur is a uniform disc of radius A (d - s) / d on the plane of focus, so
   the image's second moment about its centroid gives the radius actually used:
   R = sqrt(2 M2 - r_img^2 - 1/3 px^2) (r_img: the disc's own image radius; M2 from the pixel
   centres of the box-filtered image exceeds the true one by 1/6 px^2, the box's own moment). Also the image's integral must equal Le x the disc's area on the
   plane of focus (a thin lens moves light, it does not add or remove it).
"""
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_rod as rr  # noqa: E402


def rect_spec(cam_pos, look_at):
    return {"geometry": [], "sources": [{"type": "lambertian_rect", "flux_lm": 0.12566370614359174,
                                         "center": [0, 0, 501], "normal": [0, 0, -1], "up": [0, 1, 0],
                                         "size": [20, 20]}],
            "detectors": [{"type": "luminance_camera", "position": cam_pos, "look_at": look_at,
                           "up": [0, 1, 0], "fov_deg": 1.6, "pixels": [64, 64]}]}


def disc_spec(dist, r, A, s):
    le = 1000.0
    flux = le * math.pi * math.pi * r * r * 1e-6
    return {"geometry": [], "sources": [{"type": "lambertian_disc", "flux_lm": flux,
                                         "center": [0, 0, dist - 100.0], "normal": [0, 0, -1], "radius": r}],
            "detectors": [{"type": "luminance_camera", "position": [0, 0, -100], "look_at": [0, 0, 0],
                           "up": [0, 1, 0], "fov_deg": 4, "pixels": [64, 64],
                           "aperture_radius_mm": A, "focus_distance_mm": s}]}


def render(spec, samples, tmp):
    sc = rr.read_spec(spec)
    scene, settings = rr.build_scene(sc, samples, 1)
    lum, dt, _ = rr.render_to_luminance(scene, samples, tmp, warmup=False)
    os.remove(tmp + ".exr")
    return sc, lum, settings


def main(argv):
    out = argv[0]
    samples = int(argv[1]) if len(argv) > 1 else 4096
    tmp = os.path.splitext(out)[0] + ".tmp"
    res = {"blender_version": rr.bpy.app.version_string, "samples": samples}

    # 1. emission calibration, front and back
    sc, lum, st = render(rect_spec([0, 0, 400], [0, 0, 501]), 16, tmp)
    vals = [v for row in lum for v in row]
    le = sc["source"]["luminance_cd_m2"]
    res["emission"] = {"Le_cd_m2": le, "strength_set": st["emission_strength"],
                       "rendered_mean": sum(vals) / len(vals), "rendered_min": min(vals), "rendered_max": max(vals),
                       "factor_rendered_over_strength": (sum(vals) / len(vals)) / st["emission_strength"]}
    sc, lum, st = render(rect_spec([0, 0, 600], [0, 0, 501]), 16, tmp)
    vals = [v for row in lum for v in row]
    res["emission"]["back_face_max"] = max(vals)

    # 2. thin lens
    A, s, r = 2.0, 100.0, 0.5
    res["dof"] = []
    for dist in (300.0, 600.0):
        sc, lum, st = render(disc_spec(dist, r, A, s), samples, tmp)
        h = len(lum)
        w = len(lum[0])
        half_h_mm = s * math.tan(math.radians(2.0))  # plane of focus, half height
        px_mm = 2 * half_h_mm / h
        tot = sum(v for row in lum for v in row)
        cx = sum((x + 0.5) * v for row in lum for x, v in enumerate(row)) / tot
        cy = sum((y + 0.5) * v for y, row in enumerate(lum) for v in row) / tot
        m2 = sum(((x + 0.5 - cx) ** 2 + (y + 0.5 - cy) ** 2) * v
                 for y, row in enumerate(lum) for x, v in enumerate(row)) / tot
        r_img_px = r * s / dist / px_mm
        R_px = math.sqrt(max(0.0, 2 * m2 - 1.0 / 3.0 - r_img_px ** 2))
        R_expected_mm = A * (dist - s) / dist
        # integral check: sum(value x pixel area on the focus plane) vs Le x pi r_img^2
        integral = tot * px_mm * px_mm
        integral_expected = sc["source"]["luminance_cd_m2"] * math.pi * (r * s / dist) ** 2
        res["dof"].append({"distance_mm": dist, "aperture_radius_mm": A, "focus_distance_mm": s,
                           "camera": st["camera"], "centroid_px": [cx, cy],
                           "blur_radius_expected_mm": R_expected_mm, "blur_radius_measured_mm": R_px * px_mm,
                           "aperture_radius_measured_mm": R_px * px_mm * dist / (dist - s),
                           "integral_ratio": integral / integral_expected})
    with open(out, "w") as f:
        json.dump(res, f, indent=2)
    print(json.dumps(res, indent=2))
    e = res["emission"]
    print(f"calibrate.py: emission rendered/strength = {e['factor_rendered_over_strength']:.6f}, "
          f"back face max = {e['back_face_max']:g}; thin lens A = {A:g} mm measured as "
          + ", ".join(f"{d['aperture_radius_measured_mm']:.4f} mm (d = {d['distance_mm']:g}, "
                      f"integral ratio {d['integral_ratio']:.4f})" for d in res["dof"]))
    return 0


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(main(argv))
