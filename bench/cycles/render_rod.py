"""Render a lightguide benchmark spec with Blender Cycles (the peer side of bench/cycles).

Run:
  blender -b --factory-startup -noaudio -P bench/cycles/render_rod.py -- SPEC.json OUT_PREFIX SAMPLES [SEED]

Writes OUT_PREFIX.csv (px,py,luminance_cd_m2; py = 0 is the TOP row, like lightguide's camera CSV)
and OUT_PREFIX.json (samples, render_seconds, warmup_seconds, blender_version, settings).

Supported specs (anything else fails with exit 2): at most one axis-aligned `box` of a `dielectric`
material (only `ior`), exactly one `lambertian_rect` or `lambertian_disc`, exactly one
`luminance_camera` (pinhole, or thin lens with `aperture_radius_mm` + `focus_distance_mm`).
A spec with no box at all is accepted for the calibration scenes (bench/cycles/calibrate.py).

1 Blender unit = 1 mm. The emitter is single-sided: its back face is black and opaque.

Environment knobs (for experiments; the benchmark uses the defaults):
  LG_CYCLES_MATERIAL   glass (default: Glass BSDF, sharp) | principled (Principled, transmission 1)
  LG_CYCLES_WARMUP     1 (default): one 1-sample render before the timed one; 0: none
  LG_CYCLES_EMISSION_FACTOR  multiplies Le to get the Emission strength (default 1.0, the
                       calibrated value: strength 1 renders as radiance 1)
  LG_CYCLES_BOUNCES    every bounce limit (default 128)
  LG_CYCLES_ROD_SEGMENTS  cut the box into N slabs along its longest axis (default 1) to test
                       long-thin-triangle leaks; internal faces are not created.
"""
import json
import math
import os
import sys
import time
from array import array

import bpy

EMISSION_FACTOR = float(os.environ.get("LG_CYCLES_EMISSION_FACTOR", "1.0"))
DISC_SEGMENTS = 512
BOUNCES = int(os.environ.get("LG_CYCLES_BOUNCES", "128"))


class SpecError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Spec reading (strict: only what the two bench specs use).

def _vec3(obj, key, where, default=None):
    if key not in obj:
        if default is not None:
            return default
        raise SpecError(f"{where}: missing '{key}'")
    v = obj[key]
    if not (isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v)):
        raise SpecError(f"{where}/{key}: must be [x, y, z]")
    return [float(x) for x in v]


def _num(obj, key, where, positive=True):
    if key not in obj:
        raise SpecError(f"{where}: missing '{key}'")
    v = obj[key]
    if not isinstance(v, (int, float)) or isinstance(v, bool) or (positive and not v > 0):
        raise SpecError(f"{where}/{key}: must be a {'positive ' if positive else ''}number")
    return float(v)


def _only_keys(obj, allowed, where):
    extra = sorted(set(obj) - set(allowed))
    if extra:
        raise SpecError(f"{where}: unsupported key(s) {extra} (this Cycles port supports {sorted(allowed)})")


def _norm(v):
    n = math.sqrt(sum(x * x for x in v))
    if n == 0:
        raise SpecError("zero-length direction")
    return [x / n for x in v]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def read_spec(spec):
    """Return a plain dict describing the scene, or raise SpecError."""
    if not isinstance(spec, dict):
        raise SpecError("spec must be a JSON object")
    # 'solver' is lightguide's own setting block: ignored here (Cycles settings are fixed).
    _only_keys(spec, {"name", "description", "materials", "geometry", "sources", "detectors", "solver"}, "/")
    materials = spec.get("materials", {})
    if not isinstance(materials, dict):
        raise SpecError("/materials: must be an object")

    geometry = spec.get("geometry", [])
    if not isinstance(geometry, list) or len(geometry) > 1:
        raise SpecError("/geometry: this port supports at most one box")
    box = None
    if geometry:
        g = geometry[0]
        _only_keys(g, {"id", "type", "material", "center", "size"}, "/geometry/0")
        if g.get("type") != "box":
            raise SpecError(f"/geometry/0/type: '{g.get('type')}' unsupported (only 'box')")
        size = _vec3(g, "size", "/geometry/0")
        if not all(s > 0 for s in size):
            raise SpecError("/geometry/0/size: must be positive")
        mname = g.get("material")
        if mname not in materials:
            raise SpecError(f"/geometry/0/material: '{mname}' not in /materials")
        m = materials[mname]
        _only_keys(m, {"type", "ior"}, f"/materials/{mname}")
        if m.get("type") != "dielectric":
            raise SpecError(f"/materials/{mname}/type: only 'dielectric' is supported")
        box = {"center": _vec3(g, "center", "/geometry/0"), "size": size,
               "ior": _num(m, "ior", f"/materials/{mname}")}

    sources = spec.get("sources", [])
    if not isinstance(sources, list) or len(sources) != 1:
        raise SpecError("/sources: exactly one source is supported")
    s = sources[0]
    st = s.get("type")
    if st == "lambertian_rect":
        _only_keys(s, {"id", "type", "flux_lm", "center", "normal", "up", "size"}, "/sources/0")
        size = s.get("size")
        if not (isinstance(size, list) and len(size) == 2 and all(isinstance(x, (int, float)) and x > 0 for x in size)):
            raise SpecError("/sources/0/size: must be [w, h] > 0")
        area_mm2 = float(size[0]) * float(size[1])
        src = {"type": st, "size": [float(size[0]), float(size[1])],
               "up": _vec3(s, "up", "/sources/0", default=[0.0, 1.0, 0.0])}
    elif st == "lambertian_disc":
        _only_keys(s, {"id", "type", "flux_lm", "center", "normal", "radius"}, "/sources/0")
        r = _num(s, "radius", "/sources/0")
        area_mm2 = math.pi * r * r
        src = {"type": st, "radius": r}
    else:
        raise SpecError(f"/sources/0/type: '{st}' unsupported (lambertian_rect, lambertian_disc)")
    flux = _num(s, "flux_lm", "/sources/0")
    src.update({"center": _vec3(s, "center", "/sources/0"), "normal": _norm(_vec3(s, "normal", "/sources/0")),
                "flux_lm": flux, "area_mm2": area_mm2,
                # lightguide's definition: luminance = flux / (pi * area in m^2)
                "luminance_cd_m2": flux / (math.pi * area_mm2 * 1e-6)})

    dets = spec.get("detectors", [])
    if not isinstance(dets, list) or len(dets) != 1:
        raise SpecError("/detectors: exactly one luminance_camera is supported")
    d = dets[0]
    _only_keys(d, {"id", "type", "position", "look_at", "up", "fov_deg", "pixels",
                   "aperture_radius_mm", "focus_distance_mm"}, "/detectors/0")
    if d.get("type") != "luminance_camera":
        raise SpecError(f"/detectors/0/type: '{d.get('type')}' unsupported (luminance_camera)")
    px = d.get("pixels", [64, 64])
    if not (isinstance(px, list) and len(px) == 2 and all(isinstance(x, int) and x > 0 for x in px)):
        raise SpecError("/detectors/0/pixels: must be [w, h] positive integers")
    cam = {"id": d.get("id", "eye"), "position": _vec3(d, "position", "/detectors/0"),
           "look_at": _vec3(d, "look_at", "/detectors/0"),
           "up": _vec3(d, "up", "/detectors/0", default=[0.0, 1.0, 0.0]),
           "fov_deg": _num(d, "fov_deg", "/detectors/0"), "pixels": px,
           "aperture_radius_mm": 0.0, "focus_distance_mm": None}
    if not cam["fov_deg"] < 180:
        raise SpecError("/detectors/0/fov_deg: must be < 180")
    if ("aperture_radius_mm" in d) != ("focus_distance_mm" in d):
        raise SpecError("/detectors/0: aperture_radius_mm and focus_distance_mm go together")
    if "aperture_radius_mm" in d:
        cam["aperture_radius_mm"] = _num(d, "aperture_radius_mm", "/detectors/0")
        cam["focus_distance_mm"] = _num(d, "focus_distance_mm", "/detectors/0")
    return {"name": spec.get("name", ""), "box": box, "source": src, "camera": cam}


# ---------------------------------------------------------------------------------------------
# Scene building.

def _clear_scene():
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.cameras,
                 bpy.data.lights, bpy.data.worlds, bpy.data.images):
        for item in list(coll):
            if getattr(item, "type", None) != "RENDER_RESULT":
                coll.remove(item)


def _glass_material(ior, kind):
    mat = bpy.data.materials.new("dielectric")
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.target = "CYCLES"
    if kind == "glass":
        bsdf = nt.nodes.new("ShaderNodeBsdfGlass")
        bsdf.distribution = "SHARP"
        bsdf.inputs["Color"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Roughness"].default_value = 0.0
        bsdf.inputs["IOR"].default_value = ior
    elif kind == "principled":
        bsdf = nt.nodes.new("ShaderNodeBsdfPrincipled")
        bsdf.distribution = "GGX"
        bsdf.inputs["Base Color"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Metallic"].default_value = 0.0
        bsdf.inputs["Roughness"].default_value = 0.0
        bsdf.inputs["Transmission"].default_value = 1.0
        bsdf.inputs["Transmission Roughness"].default_value = 0.0
        bsdf.inputs["IOR"].default_value = ior
        bsdf.inputs["Specular"].default_value = ((ior - 1) / (ior + 1)) ** 2 / 0.08
    else:
        raise SpecError(f"LG_CYCLES_MATERIAL: unknown '{kind}' (glass, principled)")
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def _emitter_material(strength):
    """Emission on the front face, opaque black on the back (Geometry.Backfacing mixes to black)."""
    mat = bpy.data.materials.new("emitter")
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.target = "CYCLES"
    em = nt.nodes.new("ShaderNodeEmission")
    em.inputs["Color"].default_value = (1, 1, 1, 1)
    em.inputs["Strength"].default_value = strength
    black = nt.nodes.new("ShaderNodeBsdfDiffuse")  # colour 0: absorbs everything, emits nothing
    black.inputs["Color"].default_value = (0, 0, 0, 1)
    geo = nt.nodes.new("ShaderNodeNewGeometry")
    mix = nt.nodes.new("ShaderNodeMixShader")
    nt.links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
    nt.links.new(em.outputs["Emission"], mix.inputs[1])
    nt.links.new(black.outputs["BSDF"], mix.inputs[2])
    nt.links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return mat


def _mesh_object(name, verts, faces, mat):
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    me.validate()
    me.update()
    for p in me.polygons:
        p.use_smooth = False
    me.materials.append(mat)
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def _box_mesh(center, size, segments):
    """Closed box with outward normals; optionally cut into `segments` slabs along the longest axis
    (side faces only are split, no internal faces), to shorten long thin triangles."""
    ax = max(range(3), key=lambda i: size[i])
    o1, o2 = [i for i in range(3) if i != ax]
    verts, faces = [], []
    # corners of the cross-section, counter-clockwise seen from +ax (so side faces point outward)
    cs = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    if (o1, o2, ax) not in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        o1, o2 = o2, o1  # keep (o1, o2, ax) right-handed
    for k in range(segments + 1):
        t = -0.5 + k / segments
        for a, b in cs:
            p = [0.0, 0.0, 0.0]
            p[ax] = center[ax] + t * size[ax]
            p[o1] = center[o1] + 0.5 * a * size[o1]
            p[o2] = center[o2] + 0.5 * b * size[o2]
            verts.append(tuple(p))
    for k in range(segments):
        lo, hi = 4 * k, 4 * (k + 1)
        for j in range(4):
            j2 = (j + 1) % 4
            faces.append((lo + j, lo + j2, hi + j2, hi + j))
    faces.append((3, 2, 1, 0))  # the -ax end cap, outward
    top = 4 * segments
    faces.append((top + 0, top + 1, top + 2, top + 3))  # the +ax end cap
    return verts, faces


def _check_outward(ob, center):
    me = ob.data
    for p in me.polygons:
        c = p.center
        if _dot([c[i] - center[i] for i in range(3)], list(p.normal)) <= 0:
            raise RuntimeError("box mesh has an inward-facing polygon")


def _emitter_mesh(src):
    n = src["normal"]
    c = src["center"]
    if src["type"] == "lambertian_rect":
        up = src["up"]
        t = _norm([up[i] - n[i] * _dot(n, up) for i in range(3)])
        s = _cross(t, n)  # lightguide's frame: s = t x n (width along s, height along t)
        w, h = src["size"]
        pts = [(-0.5 * w, -0.5 * h), (0.5 * w, -0.5 * h), (0.5 * w, 0.5 * h), (-0.5 * w, 0.5 * h)]
    else:
        t = _norm(_cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else _cross(n, [0.0, 1.0, 0.0]))
        s = _cross(t, n)
        # polygon with the circle's area
        m = DISC_SEGMENTS
        r = src["radius"] * math.sqrt(2 * math.pi / (m * math.sin(2 * math.pi / m)))
        pts = [(r * math.cos(2 * math.pi * k / m), r * math.sin(2 * math.pi * k / m)) for k in range(m)]
    verts = [tuple(c[i] + a * s[i] + b * t[i] for i in range(3)) for a, b in pts]
    # (s, t, n) is right-handed, so counter-clockwise in (s, t) gives normal +n: the emitting side
    return verts, [tuple(range(len(verts)))]


def _camera(cam):
    from mathutils import Matrix
    pos, f = cam["position"], _norm([cam["look_at"][i] - cam["position"][i] for i in range(3)])
    r = _norm(_cross(f, cam["up"]))
    u = _cross(r, f)
    cd = bpy.data.cameras.new("eye")
    cd.type = "PERSP"
    cd.sensor_fit = "VERTICAL"
    cd.angle_y = math.radians(cam["fov_deg"])
    cd.shift_x = cd.shift_y = 0.0
    cd.clip_start = 1e-3
    cd.clip_end = 1e6
    ob = bpy.data.objects.new("eye", cd)
    # Blender cameras look along local -Z with local +Y up and +X right.
    ob.matrix_world = Matrix(((r[0], u[0], -f[0], pos[0]),
                              (r[1], u[1], -f[1], pos[1]),
                              (r[2], u[2], -f[2], pos[2]),
                              (0, 0, 0, 1)))
    bpy.context.scene.collection.objects.link(ob)
    bpy.context.scene.camera = ob
    dof = {"use_dof": False}
    if cam["aperture_radius_mm"] > 0:
        # Cycles (intern/cycles/blender/camera.cpp): aperture radius [Blender units] =
        #   lens_mm * 1e-3 / (2 * fstop), whatever the scene's unit scale. With 1 BU = 1 mm:
        #   fstop = lens_mm * 1e-3 / (2 * radius_mm). Verified by bench/cycles/calibrate.py.
        A = cam["aperture_radius_mm"]
        cd.dof.use_dof = True
        cd.dof.focus_object = None
        cd.dof.focus_distance = cam["focus_distance_mm"]
        cd.dof.aperture_fstop = cd.lens * 1e-3 / (2.0 * A)
        cd.dof.aperture_blades = 0  # circular
        cd.dof.aperture_rotation = 0.0
        cd.dof.aperture_ratio = 1.0
        dof = {"use_dof": True, "focus_distance": cd.dof.focus_distance,
               "aperture_fstop": cd.dof.aperture_fstop, "lens_mm": cd.lens,
               "aperture_radius_bu": cd.lens * 1e-3 / (2.0 * cd.dof.aperture_fstop),
               "aperture_blades": 0}
    return ob, {"lens_mm": cd.lens, "sensor_height_mm": cd.sensor_height, "sensor_fit": cd.sensor_fit,
                "angle_y_deg": math.degrees(cd.angle_y), "clip_start": cd.clip_start,
                "clip_end": cd.clip_end, "dof": dof}


def _set(obj, attr, value, log, key=None):
    """Set a property if this Blender has it; record what was set (or that it is missing)."""
    if hasattr(obj, attr):
        setattr(obj, attr, value)
        log[key or attr] = getattr(obj, attr)
    else:
        log[key or attr] = "n/a in this Blender"


def build_scene(sc, samples, seed, material_kind="glass", rod_segments=1):
    _clear_scene()
    scene = bpy.context.scene
    settings = {}
    scene.render.engine = "CYCLES"
    cy = scene.cycles
    _set(cy, "device", "CPU", settings)
    _set(cy, "feature_set", "SUPPORTED", settings)
    _set(cy, "shading_system", False, settings)  # SVM, not OSL
    _set(cy, "samples", samples, settings)
    _set(cy, "use_adaptive_sampling", False, settings)
    _set(cy, "use_denoising", False, settings)
    _set(cy, "use_preview_denoising", False, settings)
    _set(cy, "time_limit", 0.0, settings)
    _set(cy, "seed", seed, settings)
    _set(cy, "use_animated_seed", False, settings)
    for attr in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "volume_bounces", "transparent_max_bounces"):
        _set(cy, attr, BOUNCES, settings)
    _set(cy, "min_light_bounces", 0, settings)
    _set(cy, "min_transparent_bounces", 0, settings)
    _set(cy, "caustics_reflective", True, settings)
    _set(cy, "caustics_refractive", True, settings)
    _set(cy, "blur_glossy", 0.0, settings, "blur_glossy (filter_glossy)")
    _set(cy, "sample_clamp_direct", 0.0, settings)
    _set(cy, "sample_clamp_indirect", 0.0, settings)
    _set(cy, "light_sampling_threshold", 0.0, settings)
    _set(cy, "use_guiding", False, settings)  # path guiding (3.4+): off, plain path tracing
    _set(cy, "use_fast_gi", False, settings)
    _set(cy, "pixel_filter_type", "BOX", settings)
    _set(cy, "filter_width", 1.0, settings)
    _set(cy, "film_exposure", 1.0, settings, "film_exposure (1.0 = 0 stops)")
    _set(cy, "use_camera_cull", False, settings)
    _set(cy, "use_distance_cull", False, settings)
    _set(cy, "use_auto_tile", False, settings)
    settings["sampling_pattern"] = cy.sampling_pattern
    settings["scrambling_distance"] = cy.scrambling_distance
    settings["light_tree"] = getattr(cy, "use_light_tree", "n/a in this Blender")
    settings["direct_light_sampling_type"] = getattr(cy, "direct_light_sampling_type", "n/a")
    for vl in scene.view_layers:
        vl.cycles.use_denoising = False
        vl.use_pass_combined = True
    settings["view_layer_denoising"] = False
    r = scene.render
    r.threads_mode = "FIXED"
    r.threads = 2
    settings["threads"] = r.threads
    r.resolution_x, r.resolution_y = sc["camera"]["pixels"]
    r.resolution_percentage = 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.use_border = False
    r.film_transparent = False
    r.use_persistent_data = False
    r.use_motion_blur = False
    r.use_compositing = False
    r.use_sequencer = False
    vs = scene.view_settings
    vs.view_transform = "Standard"
    vs.look = "None"
    vs.exposure = 0.0
    vs.gamma = 1.0
    vs.use_curve_mapping = False
    scene.display_settings.display_device = "sRGB"
    settings["view_transform"] = vs.view_transform
    settings["look"] = vs.look
    scene.unit_settings.system = "METRIC"
    scene.unit_settings.scale_length = 0.001  # display only: 1 BU = 1 mm
    settings["units"] = "1 Blender unit = 1 mm"

    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    bg = world.node_tree.nodes.get("Background")
    bg.inputs["Color"].default_value = (0, 0, 0, 1)
    bg.inputs["Strength"].default_value = 0.0
    scene.world = world
    settings["world_strength"] = 0.0

    if sc["box"] is not None:
        b = sc["box"]
        mat = _glass_material(b["ior"], material_kind)
        verts, faces = _box_mesh(b["center"], b["size"], rod_segments)
        ob = _mesh_object("rod", verts, faces, mat)
        _check_outward(ob, b["center"])
        settings["material"] = ("Glass BSDF (Sharp), colour 1, roughness 0, IOR %g" % b["ior"]
                                if material_kind == "glass" else
                                "Principled BSDF, transmission 1, roughness 0, IOR %g" % b["ior"])
        settings["rod_segments"] = rod_segments
    src = sc["source"]
    strength = EMISSION_FACTOR * src["luminance_cd_m2"]
    verts, faces = _emitter_mesh(src)
    em_ob = _mesh_object("emitter", verts, faces, _emitter_material(strength))
    nrm = list(em_ob.data.polygons[0].normal)
    if _dot(nrm, src["normal"]) < 0.999:
        raise RuntimeError("emitter mesh normal does not match the spec normal")
    settings["emission_strength"] = strength
    settings["emission_factor"] = EMISSION_FACTOR
    settings["emitter"] = "Emission (white) mixed to black Diffuse by Geometry.Backfacing (single-sided)"
    _, cam_settings = _camera(sc["camera"])
    settings["camera"] = cam_settings
    bpy.context.view_layer.update()
    return scene, settings


# ---------------------------------------------------------------------------------------------
# Rendering and read-back.

def _render(scene, samples, exr_path):
    scene.cycles.samples = samples
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=False)
    dt = time.perf_counter() - t0
    img = bpy.data.images["Render Result"]
    s = scene.render.image_settings
    s.file_format = "OPEN_EXR"
    s.color_depth = "32"
    s.exr_codec = "ZIP"
    s.color_mode = "RGBA"
    img.save_render(filepath=exr_path, scene=scene)
    return dt


def _read_exr(path, w, h):
    im = bpy.data.images.load(path, check_existing=False)
    if tuple(im.size) != (w, h):
        raise RuntimeError(f"read back {tuple(im.size)}, expected {(w, h)}")
    buf = array("f", bytes(4 * 4 * w * h))
    im.pixels.foreach_get(buf)
    bpy.data.images.remove(im)
    # Blender rows start at the bottom; lightguide's py = 0 is the top row.
    lum = [[0.0] * w for _ in range(h)]
    for row in range(h):
        py = h - 1 - row
        for px in range(w):
            k = 4 * (row * w + px)
            r, g, b = buf[k], buf[k + 1], buf[k + 2]
            lum[py][px] = 0.2126 * r + 0.7152 * g + 0.0722 * b
    return lum


def render_to_luminance(scene, samples, tmp_prefix, warmup=True):
    w, h = scene.render.resolution_x, scene.render.resolution_y
    warm = None
    if warmup:
        warm = _render(scene, 1, tmp_prefix + ".warmup.exr")
        os.remove(tmp_prefix + ".warmup.exr")
    exr = tmp_prefix + ".exr"
    dt = _render(scene, samples, exr)
    return _read_exr(exr, w, h), dt, warm


def write_csv(path, lum):
    with open(path, "w") as f:
        f.write("px,py,luminance_cd_m2\n")
        for py, row in enumerate(lum):
            for px, v in enumerate(row):
                f.write(f"{px},{py},{v:.9g}\n")


def main(argv):
    if len(argv) not in (3, 4):
        sys.stderr.write("usage: blender -b --factory-startup -noaudio -P render_rod.py -- "
                         "SPEC.json OUT_PREFIX SAMPLES [SEED]\n")
        return 2
    spec_path, prefix, samples = argv[0], argv[1], int(argv[2])
    seed = int(argv[3]) if len(argv) == 4 else 0
    try:
        with open(spec_path) as f:
            sc = read_spec(json.load(f))
        kind = os.environ.get("LG_CYCLES_MATERIAL", "glass")
        segs = int(os.environ.get("LG_CYCLES_ROD_SEGMENTS", "1"))
        scene, settings = build_scene(sc, samples, seed, kind, segs)
    except (SpecError, ValueError, OSError) as e:
        sys.stderr.write(f"render_rod.py: {spec_path}: {e}\n")
        return 2
    warm_flag = os.environ.get("LG_CYCLES_WARMUP", "1") != "0"
    os.makedirs(os.path.dirname(os.path.abspath(prefix)), exist_ok=True)
    lum, dt, warm = render_to_luminance(scene, samples, prefix, warm_flag)
    write_csv(prefix + ".csv", lum)
    n = sum(len(r) for r in lum)
    meta = {"spec": os.path.abspath(spec_path), "samples": samples, "seed": seed,
            "render_seconds": dt, "warmup_seconds": warm,
            "timing": "perf_counter around bpy.ops.render.render(write_still=False) only; it includes "
                      "Cycles' scene sync and BVH build of this tiny scene; warm-up = the same for 1 sample",
            "blender_version": bpy.app.version_string,
            "luminance_cd_m2_expected_emitter": sc["source"]["luminance_cd_m2"],
            "mean_luminance_cd_m2": sum(sum(r) for r in lum) / n,
            "settings": settings}
    with open(prefix + ".json", "w") as f:
        json.dump(meta, f, indent=2)
    print(f"render_rod.py: {samples} spp in {dt:.3f} s (warm-up {warm}), mean {meta['mean_luminance_cd_m2']:.6g} cd/m^2"
          f" -> {prefix}.csv")
    return 0


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    rc = main(argv)
    sys.stdout.flush()
    if rc:
        sys.exit(rc)
