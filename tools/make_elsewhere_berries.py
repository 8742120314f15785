"""Blender script: builds 12 strawberry meshes with Blender's own primitives and modifiers (a UV
sphere reshaped along a profile of our own, a displace modifier with a clouds texture on some,
decimate, triangulate), paints their textures, and exports them as COLLADA, Wavefront OBJ and
binary glTF in mixed units and axis conventions, with the two library files calyx.jsonl and
bare.jsonl. A held-out test set that berrysynth's generator did not make.
Run: blender -b --factory-startup --python tools/make_elsewhere_berries.py -- OUTDIR
(tools/make-elsewhere-berries runs it for scenes/test/elsewhere/). Deterministic: fixed seeds."""
import json
import math
import os
import random
import re
import sys

import bpy
import numpy as np
from mathutils import Matrix, Vector
from mathutils.kdtree import KDTree

OUT = os.path.abspath(sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else "scenes/test/elsewhere")
os.makedirs(OUT, exist_ok=True)

# (name, shape, format, units, tip direction in the FILE's coordinates, calyx, noise, bend, width mm, aspect)
BERRIES = [
    ("eb01_egg", "egg", "glb", "m", (0, -1, 0), True, True, 0.00, 28, 1.25),
    ("eb02_heart", "heart", "glb", "m", (0, 0, -1), False, False, 0.00, 25, 1.18),
    ("eb03_long", "long", "dae", "cm", (0, 0, -1), True, False, 0.10, 33, 1.60),
    ("eb04_wedge", "wedge", "obj", "mm", (0, -1, 0), False, True, 0.00, 23, 1.30),
    ("eb05_round", "round", "glb", "m", (0, 1, 0), True, False, 0.00, 36, 1.02),
    ("eb06_conical", "conical", "dae", "m", (1, 0, 0), False, True, 0.08, 30, 1.40),
    ("eb07_heart", "heart", "obj", "m", (0, -1, 0), True, True, 0.00, 27, 1.22),
    ("eb08_long", "long", "glb", "m", (1, 0, 0), False, True, 0.12, 38, 1.50),
    ("eb09_egg", "egg", "dae", "cm", (0, -1, 0), True, False, 0.00, 31, 1.20),
    ("eb10_wedge", "wedge", "obj", "m", (0, 0, 1), True, True, 0.05, 35, 1.35),
    ("eb11_conical", "conical", "obj", "mm", (0, 1, 0), False, False, 0.00, 38, 1.45),
    ("eb12_round", "round", "dae", "m", (0, 0, -1), False, True, 0.00, 26, 1.05),
]

# Profile of each shape: shoulder length ts (share of the length that rounds the stem end), taper
# exponent k of the lower part (0.5 rounded, 1 a cone), heart dimple at the stem, cross-section squash.
SHAPES = {
    "egg": dict(ts=0.38, k=0.55, dip=0.0, squash=0.0),
    "heart": dict(ts=0.24, k=0.70, dip=0.10, squash=0.0),
    "long": dict(ts=0.22, k=0.75, dip=0.03, squash=0.0),
    "wedge": dict(ts=0.18, k=0.70, dip=0.02, squash=0.22),
    "round": dict(ts=0.45, k=0.50, dip=0.05, squash=0.0),
    "conical": dict(ts=0.28, k=0.70, dip=0.04, squash=0.0),
}


def profile(t, ts, k):
    """Radius (max 1) at t = 0 (stem) .. 1 (tip)."""
    if t <= ts:
        s = t / ts
        return math.sqrt(max(0.0, 1.0 - (1.0 - s) ** 2))
    return ((1.0 - t) / (1.0 - ts)) ** k


def to_file(v, fmt):
    """Blender coordinates to the file's: glTF and OBJ are written Y-up (x, z, -y); DAE stays Z-up."""
    if fmt == "dae":
        return Vector(v)
    return Vector((v[0], v[2], -v[1]))


def from_file(v, fmt):
    if fmt == "dae":
        return Vector(v)
    return Vector((v[0], -v[2], v[1]))


def save_png(name, rgb):
    """rgb: (h, w, 3) floats 0-1, row 0 at the image's bottom (v = 0). Returns the image."""
    h, w, _ = rgb.shape
    img = bpy.data.images.new(name, w, h, alpha=False)
    px = np.ones((h, w, 4), np.float32)
    px[..., :3] = np.clip(rgb, 0, 1)
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw = os.path.join(OUT, name + ".png")
    img.file_format = "PNG"
    img.save()
    return img


def paint_body(rng, w=512, h=256):
    """Berry texture on the sphere's UVs (u around, v = 0 tip .. 1 stem): red from dark red to
    orange-red, mottled, optional pale shoulders, achene dots in staggered rows."""
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    U, V = np.meshgrid(u, v)
    dark = np.array([rng.uniform(0.32, 0.5), rng.uniform(0.01, 0.04), rng.uniform(0.02, 0.05)])
    light = np.array([rng.uniform(0.8, 0.95), rng.uniform(0.16, 0.3), rng.uniform(0.05, 0.1)])
    tip_dark = rng.random() < 0.5  # which end is the darker one
    g = V if tip_dark else 1 - V
    ph = [rng.uniform(0, 6.3) for _ in range(4)]
    mott = 0.5 + 0.25 * np.sin(2 * np.pi * (3 * U + ph[0]) + 4 * V) + 0.25 * np.sin(2 * np.pi * (2 * V + ph[1]) + 5 * U)
    mix = np.clip(0.65 * g + 0.35 * mott, 0, 1)[..., None]
    rgb = dark * (1 - mix) + light * mix
    if rng.random() < 0.5:  # whitish shoulders near the calyx
        pale = np.array([0.93, 0.76, 0.58])
        top = rng.uniform(0.84, 0.9)
        a = np.clip((V - top) / 0.08, 0, 1) * (0.45 + 0.25 * mott)
        rgb = rgb * (1 - a[..., None]) + pale * a[..., None]
    yellow = rng.random() < 0.6
    seed_col = np.array([0.88, 0.74, 0.28]) if yellow else np.array([0.22, 0.12, 0.05])
    rows = rng.randint(13, 18)
    for j in range(1, rows):
        vj = j / rows
        lat = math.sin(math.pi * vj)  # circumference shrinks towards the poles
        n = max(3, int(round(rng.randint(18, 24) * lat)))
        off = rng.uniform(0, 1)
        for i in range(n):
            ui = (i + off + 0.5 * (j % 2)) / n % 1.0
            vv = vj + rng.uniform(-0.15, 0.15) / rows
            du = np.minimum(np.abs(U - ui), 1 - np.abs(U - ui)) * lat * 2  # u spans twice v's length
            d = np.sqrt((du * w / 2) ** 2 + ((V - vv) * h) ** 2)  # in pixels of v
            r = rng.uniform(1.6, 2.4)
            pit = np.clip(1.5 - d / (r * 1.8), 0, 1)[..., None] * 0.45
            dot = np.clip(r - d + 0.5, 0, 1)[..., None]
            rgb = rgb * (1 - pit) + rgb * 0.35 * pit
            rgb = rgb * (1 - dot) + seed_col * dot
    return rgb


def paint_calyx(rng, w=128, h=128):
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    U, V = np.meshgrid(u, v)
    base = np.array([rng.uniform(0.08, 0.16), rng.uniform(0.3, 0.45), rng.uniform(0.06, 0.12)])
    hi = np.array([0.35, 0.6, 0.2])
    vein = np.exp(-((np.sin(np.pi * 8 * U)) ** 2) / 0.02)
    mix = np.clip(0.4 * V + 0.3 * vein, 0, 1)[..., None]
    return base * (1 - mix) + hi * mix


def material(name, img, rough):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    tex = mat.node_tree.nodes.new("ShaderNodeTexImage")
    tex.image = img
    mat.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Roughness"].default_value = rough
    bsdf.inputs["Specular"].default_value = 0.5
    return mat


def apply_modifiers(obj):
    bpy.context.view_layer.objects.active = obj
    for m in list(obj.modifiers):
        bpy.ops.object.modifier_apply(modifier=m.name)


def canonical(obj):
    """Rebuilds the mesh with its vertices sorted by position and its faces by vertex indices:
    Blender's decimate leaves the same surface in a different vertex order from run to run."""
    me = obj.data
    co = [tuple(v.co) for v in me.vertices]
    uvl = me.uv_layers.active.data
    order = sorted(range(len(co)), key=lambda i: tuple(round(c, 7) for c in co[i]))
    new = [0] * len(co)
    for k, i in enumerate(order):
        new[i] = k
    faces = []
    for p in me.polygons:
        vs = [new[me.loops[li].vertex_index] for li in p.loop_indices]
        uvs = [tuple(uvl[li].uv) for li in p.loop_indices]
        r = vs.index(min(vs))
        faces.append((vs[r:] + vs[:r], uvs[r:] + uvs[:r]))
    faces.sort(key=lambda f: f[0])
    m2 = bpy.data.meshes.new(me.name)
    m2.from_pydata([co[i] for i in order], [], [f[0] for f in faces])
    uv = m2.uv_layers.new(name="UVMap")
    for p, (_, uvs) in zip(m2.polygons, faces):
        for li, u in zip(p.loop_indices, uvs):
            uv.data[li].uv = u
        p.use_smooth = True
    # Our own normals as custom normals: Blender's sum the faces' in parallel, in no fixed order.
    m2.use_auto_smooth = True
    m2.auto_smooth_angle = math.pi
    m2.normals_split_custom_set_from_vertices([tuple(n) for n in vertex_normals(m2)])
    obj.data = m2
    bpy.data.meshes.remove(me)


def vertex_normals(me):
    """Area-weighted vertex normals, summed in a fixed order."""
    co = np.array([tuple(v.co) for v in me.vertices])
    acc = np.zeros_like(co)
    for p in me.polygons:
        vs = list(p.vertices)
        for j in range(1, len(vs) - 1):
            a, b, c = vs[0], vs[j], vs[j + 1]
            n = np.cross(co[b] - co[a], co[c] - co[a])
            acc[a] += n
            acc[b] += n
            acc[c] += n
    return acc / np.maximum(np.linalg.norm(acc, axis=1, keepdims=True), 1e-30)


def build_body(rng, shape, W, L, noise, bend):
    """A UV sphere pushed onto the profile: stem at the origin, tip at -Z. Returns (obj, stem, tip)."""
    p = SHAPES[shape]
    seg, rings = (96, 64) if noise else (rng.choice([(32, 22), (40, 26), (48, 30)]))
    bpy.ops.mesh.primitive_uv_sphere_add(segments=seg, ring_count=rings, radius=1.0)
    obj = bpy.context.object
    obj.name = "berry"
    me = obj.data
    lean = rng.uniform(-0.04, 0.04) if rng.random() < 0.5 else 0.0  # slight asymmetry
    ell = rng.uniform(0.0, 0.08)
    ell_ph = rng.uniform(0, math.pi)
    for vert in me.vertices:
        x, y, z = vert.co
        phi = math.acos(max(-1.0, min(1.0, z)))  # 0 at the stem pole
        t = phi / math.pi
        theta = math.atan2(y, x)
        cap = 0.07  # a rounded tip: a quarter ellipse over the last 7 % of the length
        if t > 1 - cap:
            r = 0.5 * W * profile(1 - cap, p["ts"], p["k"]) * math.sqrt(max(0.0, 1 - (1 - (1 - t) / cap) ** 2))
        else:
            r = 0.5 * W * profile(t, p["ts"], p["k"])
        r *= 1 + ell * math.cos(2 * (theta - ell_ph))
        cx, cy = math.cos(theta), math.sin(theta)
        if p["squash"]:  # a wedge: flatter on two sides, squarer shoulders
            cy *= 1 - p["squash"] * (1 - t)
        zz = -t * L
        if p["dip"]:  # the heart's dimple round the stem
            zz -= p["dip"] * W * max(0.0, 1 - t / 0.12) ** 2
        xc = bend * L * t * t + lean * L * math.sin(math.pi * t)
        vert.co = Vector((xc + r * cx, r * cy, zz))
    stem_i = min(range(len(me.vertices)), key=lambda i: (me.vertices[i].co.x - 0) ** 2 + me.vertices[i].co.y ** 2 + (me.vertices[i].co.z + p["dip"] * W) ** 2)
    tip_i = min(range(len(me.vertices)), key=lambda i: me.vertices[i].co.z)
    if noise:
        tex = bpy.data.textures.new("bumps", "CLOUDS")
        tex.noise_scale = rng.uniform(0.0025, 0.004)
        tex.noise_depth = 2
        strength = rng.uniform(0.0006, 0.0010)
        # What a Displace modifier with this texture does (along the normal, mid level 0.5), done
        # here because Blender 3.4's own vertex normals differ in their last bits from run to run.
        nrm = vertex_normals(me)
        for v, n in zip(me.vertices, nrm):
            v.co = v.co + Vector(n) * (strength * (tex.evaluate(v.co)[3] - 0.5))
    stem = me.vertices[stem_i].co.copy()
    tip = me.vertices[tip_i].co.copy()
    kd = KDTree(len(me.vertices))
    for i, v in enumerate(me.vertices):
        kd.insert(v.co, i)
    kd.balance()
    orig_uv = [[] for _ in me.vertices]
    for li, loop in enumerate(me.loops):
        uv = tuple(me.uv_layers.active.data[li].uv)
        if uv not in orig_uv[loop.vertex_index]:
            orig_uv[loop.vertex_index].append(uv)
    target = rng.randint(900, 2600) if noise else rng.randint(350, 2400)
    tris_now = sum(len(f.vertices) - 2 for f in me.polygons)
    if tris_now > target:
        dec = obj.modifiers.new("decimate", "DECIMATE")
        dec.ratio = target / tris_now
    obj.modifiers.new("triangulate", "TRIANGULATE")
    apply_modifiers(obj)
    # Blender's decimate puts its vertices at float positions that vary in the last bits from run
    # to run: snapping each to the nearest vertex before decimation keeps the output reproducible.
    # The same for its UVs: each corner takes the nearest of its vertex's UVs before decimation
    # (one, or two on the seam); at a pole (one UV per face there) the one nearest to the mean of
    # the face's other corners, which are exact by then.
    uvl = me.uv_layers.active.data
    src = [kd.find(v.co) for v in me.vertices]
    cands = lambda li: orig_uv[src[me.loops[li].vertex_index][1]]
    for p in me.polygons:
        for li in p.loop_indices:
            if len(cands(li)) <= 2:
                cur = Vector(uvl[li].uv)
                uvl[li].uv = min(cands(li), key=lambda u: (Vector(u) - cur).length)
    for p in me.polygons:
        exact = [Vector(uvl[li].uv) for li in p.loop_indices if len(cands(li)) <= 2]
        for li in p.loop_indices:
            if len(cands(li)) > 2:
                ref = sum(exact, Vector((0, 0))) / len(exact) if exact else Vector(uvl[li].uv)
                uvl[li].uv = min(cands(li), key=lambda u: (abs(u[0] - ref[0]), u))
    for v, (co, _, _) in zip(me.vertices, src):
        v.co = co
    # Decimation may collapse a pole inwards: the axis ends are the nearest vertices left.
    stem = min((v.co for v in me.vertices), key=lambda c: (c - stem).length).copy()
    tip = min((v.co for v in me.vertices), key=lambda c: (c - tip).length).copy()
    canonical(obj)
    return obj, stem, tip


def build_calyx(rng, W, stem):
    """Sepals (flattened low UV spheres radiating from the stem) and a short stalk, one object."""
    parts = []
    n = rng.randint(5, 10)
    for i in range(n):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=10, ring_count=5, radius=1.0)
        s = bpy.context.object
        sl = W * rng.uniform(0.3, 0.5)
        sw = sl * rng.uniform(0.4, 0.55)
        st = W * 0.012
        m = (Matrix.Translation(Vector((stem.x, stem.y, W * 0.02)))
             @ Matrix.Rotation(2 * math.pi * i / n + rng.uniform(-0.2, 0.2), 4, "Z")
             @ Matrix.Rotation(math.radians(rng.uniform(-5, 12)), 4, "Y")  # lies on the shoulder
             @ Matrix.Translation(Vector((sl * 0.5, 0, 0)))
             @ Matrix.Diagonal(Vector((sl * 0.5, sw * 0.5, st, 1))))
        s.data.transform(m)
        parts.append(s)
    bpy.ops.mesh.primitive_cylinder_add(vertices=10, radius=W * rng.uniform(0.035, 0.05), depth=1.0)
    c = bpy.context.object
    h = W * rng.uniform(0.25, 0.45)
    c.data.transform(Matrix.Translation(stem) @ Matrix.Rotation(math.radians(rng.uniform(-12, 12)), 4, "X")
                     @ Matrix.Diagonal(Vector((1, 1, h, 1))) @ Matrix.Translation(Vector((0, 0, 0.5))))
    parts.append(c)
    bpy.ops.object.select_all(action="DESELECT")
    for o in parts:
        o.select_set(True)
    bpy.context.view_layer.objects.active = parts[0]
    bpy.ops.object.join()
    cal = bpy.context.object
    cal.name = "calyx"
    cal.modifiers.new("triangulate", "TRIANGULATE")
    apply_modifiers(cal)
    canonical(cal)
    return cal


def rotation_to(d):
    """A rotation taking -Z onto d."""
    return Vector((0, 0, -1)).rotation_difference(Vector(d).normalized()).to_matrix().to_4x4()


def make(idx, spec):
    name, shape, fmt, units, file_dir, calyx, noise, bend, wmm, aspect = spec
    rng = random.Random(5100 + idx)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    W = wmm / 1000.0
    L = W * aspect
    body, stem, tip = build_body(rng, shape, W, L, noise, bend)
    body_img = save_png(name, paint_body(rng))
    body.data.materials.append(material(name + "_body", body_img, rng.uniform(0.3, 0.5)))
    objs = [body]
    if calyx:
        cal = build_calyx(rng, W, stem)
        cal_img = save_png(name + "_calyx", paint_calyx(rng))
        cal.data.materials.append(material(name + "_calyx", cal_img, 0.6))
        objs.append(cal)
    # Orientation and units: the tip along file_dir in the file, spun about the axis; some centred.
    unit = {"m": 1.0, "cm": 100.0, "mm": 1000.0}[units]
    m = (Matrix.Scale(unit, 4) @ rotation_to(from_file(file_dir, fmt))
         @ Matrix.Rotation(rng.uniform(0, 2 * math.pi), 4, "Z"))
    centre = rng.random() < 0.5
    if centre:
        pts = [m @ v.co for o in objs for v in o.data.vertices]
        lo = Vector([min(p[i] for p in pts) for i in range(3)])
        hi = Vector([max(p[i] for p in pts) for i in range(3)])
        m = Matrix.Translation(-(lo + hi) / 2) @ m
    for o in objs:
        o.data.transform(m)
    stem_b, tip_b = m @ stem, m @ tip
    # Measurements, metres, of the body alone.
    axis = (tip_b - stem_b).normalized()
    bv = np.array([tuple(v.co) for v in body.data.vertices]) / unit
    a = np.array(axis)
    perp = bv - np.outer(bv @ a, a)
    e1 = np.cross(a, [1, 0, 0] if abs(a[0]) < 0.9 else [0, 1, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    width = max(np.ptp(perp @ (math.cos(th) * e1 + math.sin(th) * e2)) for th in np.linspace(0, math.pi, 36))
    length = (tip_b - stem_b).length / unit
    tris = sum(len(f.vertices) - 2 for o in objs for f in o.data.polygons)
    path = os.path.join(OUT, name + "." + fmt)
    line = {"mesh": name + "." + fmt}
    if fmt in ("glb", "dae"):
        for nm, p in (("stem", stem_b), ("tip", tip_b)):
            e = bpy.data.objects.new(nm, None)
            e.empty_display_size = 0.003 * unit
            e.location = p
            bpy.context.scene.collection.objects.link(e)
    bpy.ops.object.select_all(action="SELECT")
    if fmt == "glb":
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_yup=True, use_selection=False,
                                  export_cameras=False, export_lights=False, export_extras=False)
        for img in bpy.data.images:  # embedded in the GLB: the PNGs beside it are not needed
            if img.filepath_raw and os.path.exists(img.filepath_raw):
                os.remove(img.filepath_raw)
    elif fmt == "dae":
        bpy.context.scene.unit_settings.scale_length = 1.0 / unit
        bpy.ops.wm.collada_export(filepath=path, selected=False, apply_modifiers=True, triangulate=True,
                                  use_texture_copies=True, use_blender_profile=False)
        with open(path) as f:
            text = f.read()
        text = re.sub(r"<created>[^<]*</created>", "<created>2026-01-01T00:00:00</created>", text)
        text = re.sub(r"<modified>[^<]*</modified>", "<modified>2026-01-01T00:00:00</modified>", text)
        with open(path, "w") as f:
            f.write(text)
    else:
        bpy.ops.wm.obj_export(filepath=path, export_selected_objects=False, forward_axis="NEGATIVE_Z", up_axis="Y",
                              global_scale=1.0, apply_modifiers=True, export_uv=True, export_normals=True,
                              export_materials=True, export_triangulated_mesh=True, path_mode="STRIP")
        line["stem"] = [round(c, 6) for c in to_file(stem_b, fmt)]
        line["tip"] = [round(c, 6) for c in to_file(tip_b, fmt)]
    if units == "mm":
        line["scale"] = 0.001
    line.update({"format": fmt, "shape": shape, "units": units,
                 "tip_axis": "".join("+" + "xyz"[i] if c > 0 else "-" + "xyz"[i] for i, c in enumerate(file_dir) if c),
                 "triangles": tris, "length_m": round(length, 5), "width_m": round(width, 5),
                 "aspect": round(length / width, 3), "calyx": calyx, "noise": noise, "centred": centre})
    return line


lines = [make(i, s) for i, s in enumerate(BERRIES, 1)]
for fname, want in (("calyx.jsonl", True), ("bare.jsonl", False)):
    with open(os.path.join(OUT, fname), "w") as f:
        for ln in lines:
            if ln["calyx"] == want:
                f.write(json.dumps(ln, separators=(",", ":")) + "\n")
print("wrote %d meshes to %s" % (len(lines), OUT))
