#!/usr/bin/python3
"""An independent reader of berrysynth's dataset format (version 2) that checks every rule of the
contract it can check from the files.

Written from /work/shared/DATASET.md (and docs/scene-spec.md for the keys it adds), not from
berrysynth's code: it decodes COCO RLE itself, projects keypoints with the image's camera (the
librealsense models of reference/camera_and_formats.md §1.2), and compares each label with the
PNGs. Every disagreement is printed as `SPEC frame F annotation A: rule: expected X, got Y`; each
rule names the format version that introduced it (`v1 ...`, `v2 ...`), so that the version-1
rules can be told apart while version 2 is being implemented.

Usage:
  dataset_v2_reader.py BERRYSYNTH      render small datasets of scenes/demo.yaml, foliage.yaml,
                                       realsense.yaml (and variants below) and check them
  dataset_v2_reader.py --dataset DIR   check an existing dataset folder, render nothing
  dataset_v2_reader.py --self-test     check hand-made 6x6 version-2 folders: a correct one
                                       passes, each deliberately broken one is caught

Besides the three specs, BERRYSYNTH mode renders: demo.yaml's second frame alone (--shard 1/2,
whose ids and labels must equal the full run's), realsense.yaml and foliage.yaml with
`sensor: {depth_noise: none}` (labels, flags and instance maps must equal the noisy run's:
"flags never depend on the sensor's noise"), realsense.yaml with `depth_noise: active_stereo`
and `output.ir_images` (the same, and ir_left/ and ir_right/ hold the images' stems), and demo.yaml through a brown_conrady and an
inverse_brown_conrady lens (keypoints must project through the lens model). Exit status 0 only
when nothing disagrees.
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np
import yaml

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
SCENES = os.path.join(ROOT, "scenes")
FRAMES = 2

# DATASET.md "Format version 2": the fixed categories (supercategory where the contract gives one).
CATEGORIES = {1: ("strawberry", "fruit"), 2: ("plant", "foliage"), 3: ("peduncle", None),
              4: ("flower", None), 5: ("ground", None), 6: ("other", None)}
FRUIT, PEDUNCLE = 1, 3
KEYPOINT_NAMES = {FRUIT: ["stem", "tip"], PEDUNCLE: ["calyx", "picking_point", "end"]}
PEDUNCLE_KEYPOINTS = KEYPOINT_NAMES[PEDUNCLE]
DEPTH_MODELS = {"ideal", "realsense_stereo", "active_stereo"}
DISTORTION_MODELS = {"none", "brown_conrady", "inverse_brown_conrady"}
FLAG_HIT_M = 0.005          # a flag-2 point lies within 5 mm of the first hit along its ray
FLAG_SLACK_M = 0.001        # what a 3x3 of depth pixels may miss of the keypoint's own ray
EXACT = 1e-12               # visib_fract = area / area_amodal "exactly" (as doubles)
UNIT = 1e-9                 # unit vectors, rotations, derived angles (doubles, rounding only)
PIXEL_REL = 1e-6            # keypoint (u, v) against the projection, relative to |u|, |v|


# ---------------------------------------------------------------------------------------------
# Conventions (DATASET.md "Conventions", "annotations.json"), each stated once.

def rle_counts(s):
    """Counts of a compressed COCO RLE string: 5-bit groups + continuation bit, offset 48, the
    last group's bit 4 the sign, each count from index 3 on delta-coded against counts[i-2]."""
    counts, data, p = [], s.encode("ascii"), 0
    while p < len(data):
        x, k, more = 0, 0, True
        while more:
            if p >= len(data):
                raise ValueError("RLE string ends inside a count")
            c = data[p] - 48
            x |= (c & 0x1F) << (5 * k)
            more = bool(c & 0x20)
            p, k = p + 1, k + 1
            if not more and (c & 0x10):
                x |= -1 << (5 * k)
        if len(counts) > 2:
            x += counts[-2]
        counts.append(x)
    return counts


def rle_string(counts):
    """The inverse of rle_counts (the self-test writes its folders with it)."""
    out = []
    for i, x in enumerate(counts):
        if i > 2:
            x -= counts[i - 2]
        more = True
        while more:
            c = x & 0x1F
            x >>= 5
            more = x != -1 if c & 0x10 else x != 0
            out.append(chr((c | 0x20 if more else c) + 48))
    return "".join(out)


def rle_decode(segmentation):
    """The H x W boolean mask: runs alternate starting with zeros, scanned column by column."""
    h, w = segmentation["size"]
    counts = rle_counts(segmentation["counts"])
    if any(c < 0 for c in counts) or sum(counts) != h * w:
        raise ValueError(f"counts {counts[:6]}... sum to {sum(counts)}, not H*W = {h * w}")
    values = np.arange(len(counts)) % 2 == 1
    return np.repeat(values, counts).reshape(w, h).T


def mask_counts(mask):
    flat = mask.T.reshape(-1).astype(np.int8)
    edges = np.flatnonzero(np.diff(flat)) + 1
    runs = np.diff(np.concatenate([[0], edges, [flat.size]])).tolist()
    return ([0] if flat.size and flat[0] else []) + runs


def mask_bbox(mask):
    """[x, y, w, h] with w = xmax - xmin + 1; None for an empty mask."""
    cols, rows = np.flatnonzero(mask.any(axis=0)), np.flatnonzero(mask.any(axis=1))
    if cols.size == 0:
        return None
    return [int(cols[0]), int(rows[0]), int(cols[-1] - cols[0] + 1), int(rows[-1] - rows[0] + 1)]


def project(camera, p):
    """Pixel (u, v) of camera-frame point p, or None behind the camera. Lens models as
    librealsense's rs2_project_point_to_pixel: brown_conrady adds the tangential term at the
    undistorted point, inverse_brown_conrady at the radially scaled one; r2 is the undistorted
    point's in both."""
    if p[2] <= 0:
        return None
    x, y = p[0] / p[2], p[1] / p[2]
    model = camera.get("distortion_model", "none")
    if model != "none":
        k1, k2, p1, p2, k3 = camera["distortion_coeffs"]
        r2 = x * x + y * y
        f = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
        rx, ry = (x * f, y * f) if model == "inverse_brown_conrady" else (x, y)
        x, y = (x * f + 2 * p1 * rx * ry + p2 * (r2 + 2 * rx * rx),
                y * f + 2 * p2 * rx * ry + p1 * (r2 + 2 * ry * ry))
    return camera["fx"] * x + camera["cx"], camera["fy"] * y + camera["cy"]


def inside(uv, width, height):
    """The image covers pixel centres 0..W-1 and half a pixel around them."""
    return uv is not None and -0.5 <= uv[0] < width - 0.5 and -0.5 <= uv[1] < height - 0.5


def near_border(uv, width, height, eps=1e-6):
    return uv is not None and min(abs(uv[0] + 0.5), abs(uv[0] - width + 0.5),
                                  abs(uv[1] + 0.5), abs(uv[1] - height + 0.5)) < eps


def azimuth_elevation_deg(v):
    elevation = math.degrees(math.asin(max(-1.0, min(1.0, -v[1]))))
    return math.degrees(math.atan2(v[0], -v[2])), elevation


def normalized(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def close(a, b, tol):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=0, atol=tol)


# ---------------------------------------------------------------------------------------------

class Report:
    """Every disagreement, as `SPEC frame F annotation A: rule: expected X, got Y`, and notes."""

    def __init__(self):
        self.errors, self.notes = [], []

    def fail(self, spec, frame, ann, rule, expected, got):
        self.errors.append(
            f"{spec} frame {frame} annotation {ann}: {rule}: expected {expected}, got {got}")

    def note(self, spec, text):
        self.notes.append(f"{spec}: {text}")


class Checker:
    """Checks one dataset folder; `spec` labels its lines, `frames` the frame indices rendered."""

    def __init__(self, out, spec, report, frames=None):
        self.out, self.spec, self.r, self.frames = out, spec, report, frames
        self.spec_yaml, self.categories = {}, {}
        self.stats = {"frames": 0, "annotations": 0, "keypoints": 0, "max_px_rel": 0.0,
                      "flag2_not_own": 0, "flag2_v1_unknown": 0, "flag2_depth_checked": 0,
                      "flag1_own_surface": 0, "max_pick_dev_m": 0.0, "zero_depth_unannotated": 0}

    def fail(self, frame, ann, rule, expected, got):
        self.r.fail(self.spec, frame, ann, rule, expected, got)

    def run(self):
        try:
            with open(os.path.join(self.out, "annotations.json")) as f:
                self.coco = json.load(f)
        except (OSError, ValueError) as e:
            self.fail("-", "-", "v1 annotations.json reads", "JSON", e)
            return
        self.check_header()
        anns_by_image = {}
        for a in self.coco.get("annotations", []):
            anns_by_image.setdefault(a.get("image_id"), []).append(a)
        self.check_ids(anns_by_image)
        for im in self.coco.get("images", []):
            self.check_image(im, anns_by_image.get(im.get("id"), []))
        self.check_folders()

    def read_png(self, frame, name, what, dtype, channels, size):
        path = os.path.join(self.out, name)
        im = cv2.imread(path, cv2.IMREAD_UNCHANGED) if os.path.isfile(path) else None
        if im is None:
            self.fail(frame, "-", f"v1 {what} file reads", name, "missing or undecodable")
            return None
        got_channels = 1 if im.ndim == 2 else im.shape[2]
        if im.dtype != dtype or got_channels != channels or (im.shape[1], im.shape[0]) != size:
            self.fail(frame, "-", f"v1 {what} format",
                      f"{np.dtype(dtype).name} x{channels} {size}",
                      f"{im.dtype.name} x{got_channels} {(im.shape[1], im.shape[0])}")
            return None
        return im

    # -- dataset level --------------------------------------------------------------------------
    def check_header(self):
        info = self.coco.get("info", {})
        for key in ("description", "version", "format_version", "generator", "date_created",
                    "seed", "scene_spec_sha256"):
            if key not in info:
                self.fail("-", "-", f"v1 info.{key} present", "a value", "missing")
        if info.get("format_version") != 2:
            self.fail("-", "-", "v2 info.format_version", 2, info.get("format_version"))
        if not str(info.get("generator", "")).startswith("berrysynth "):
            self.fail("-", "-", "v1 info.generator", "'berrysynth <version>'",
                      info.get("generator"))
        try:
            datetime.datetime.fromisoformat(str(info.get("date_created")))
        except ValueError:
            self.fail("-", "-", "v1 info.date_created ISO-8601", "a date",
                      info.get("date_created"))
        if os.environ.get("SOURCE_DATE_EPOCH") == "0" and self.frames is not None:
            if info.get("date_created") not in ("1970-01-01T00:00:00Z",
                                                "1970-01-01T00:00:00+00:00"):
                self.fail("-", "-", "v1 info.date_created from SOURCE_DATE_EPOCH=0",
                          "1970-01-01T00:00:00Z", info.get("date_created"))
        try:
            with open(os.path.join(self.out, "scene.yaml"), "rb") as f:
                text = f.read()
            self.spec_yaml = yaml.safe_load(text)
            if not isinstance(self.spec_yaml, dict):
                raise yaml.YAMLError("not a map")
        except (OSError, yaml.YAMLError) as e:
            self.spec_yaml, text = {}, None
            self.fail("-", "-", "v1 scene.yaml a readable YAML map", "scene.yaml", e)
        if "seed" in self.spec_yaml and info.get("seed") != self.spec_yaml["seed"]:
            self.fail("-", "-", "v1 info.seed = scene.yaml's seed", self.spec_yaml["seed"],
                      info.get("seed"))
        # DATASET.md does not say what is hashed; the resolved spec (scene.yaml) is assumed.
        if text is not None and info.get("scene_spec_sha256") != hashlib.sha256(text).hexdigest():
            self.fail("-", "-", "v1 info.scene_spec_sha256 = sha256(scene.yaml)",
                      hashlib.sha256(text).hexdigest(), info.get("scene_spec_sha256"))
        licenses = self.coco.get("licenses")
        if not isinstance(licenses, list) or not any(x.get("id") == 1 for x in licenses):
            self.fail("-", "-", "v1 licenses", "a list with id 1", licenses)

        listed = self.coco.get("categories", [])
        self.categories = {c.get("id"): c for c in listed}
        if sorted(self.categories) != sorted(CATEGORIES) or len(self.categories) != len(listed):
            self.fail("-", "-", "v2 categories ids", sorted(CATEGORIES),
                      [c.get("id") for c in listed])
        for cid, (name, supercategory) in CATEGORIES.items():
            c = self.categories.get(cid)
            if c is None:
                continue
            if c.get("name") != name:
                self.fail("-", "-", f"v2 categories[{cid}].name", name, c.get("name"))
            if supercategory and c.get("supercategory") != supercategory:
                self.fail("-", "-", f"v2 categories[{cid}].supercategory", supercategory,
                          c.get("supercategory"))
        fruit = self.categories.get(FRUIT, {})
        got = [fruit.get(k) for k in ("name", "supercategory", "keypoints", "skeleton")]
        if got != ["strawberry", "fruit", KEYPOINT_NAMES[FRUIT], [[1, 2]]]:
            self.fail("-", "-", "v1 categories[1] (name, supercategory, keypoints, skeleton)",
                      ["strawberry", "fruit", KEYPOINT_NAMES[FRUIT], [[1, 2]]], got)
        got = self.categories.get(PEDUNCLE, {}).get("keypoints")
        if got != KEYPOINT_NAMES[PEDUNCLE]:
            self.fail("-", "-", "v2 categories[3].keypoints", KEYPOINT_NAMES[PEDUNCLE], got)

    def check_ids(self, anns_by_image):
        images = self.coco.get("images", [])
        image_ids = [im.get("id") for im in images]
        if len(set(image_ids)) != len(image_ids):
            self.fail("-", "-", "v1 image ids unique", len(image_ids), len(set(image_ids)))
        ann_ids = [a.get("id") for a in self.coco.get("annotations", [])]
        if len(set(ann_ids)) != len(ann_ids):
            self.fail("-", "-", "v1 annotation ids unique", len(ann_ids), len(set(ann_ids)))
        for i in ann_ids:
            if not isinstance(i, int) or i < 1:
                self.fail("-", i, "v1 annotation id >= 1 (integer)", ">= 1", i)
        for image_id in set(anns_by_image) - set(image_ids):
            self.fail("-", "-", "v1 annotation image_id names an image", "an image id", image_id)
        if self.frames is not None:
            got = sorted(im.get("frame_index") for im in images)
            if got != sorted(self.frames):
                self.fail("-", "-", "v1 one image per rendered frame", sorted(self.frames), got)

    def check_folders(self):
        """The folders hold exactly the files the images name (ir_*: same stems, 8-bit)."""
        images = self.coco.get("images", [])
        for key, folder in (("file_name", "rgb"), ("depth_file_name", "depth"),
                            ("instances_file_name", "instances")):
            path = os.path.join(self.out, folder)
            named = sorted(im.get(key) for im in images)
            present = sorted(f"{folder}/{n}" for n in os.listdir(path)) \
                if os.path.isdir(path) else []
            if named != present:
                self.fail("-", "-", f"v1 {folder}/ holds exactly the images' {key}",
                          f"{len(named)} files",
                          f"{len(present)}: {sorted(set(present) ^ set(named))[:5]}")
        stems = sorted(os.path.splitext(os.path.basename(im.get("file_name", "")))[0]
                       for im in images)
        for folder in ("ir_left", "ir_right"):
            path = os.path.join(self.out, folder)
            if not os.path.isdir(path):
                continue
            names = sorted(os.listdir(path))
            if [os.path.splitext(n)[0] for n in names] != stems:
                self.fail("-", "-", f"v2 {folder}/ has the images' stems", stems[:3], names[:3])
            for n in names:
                im = cv2.imread(os.path.join(path, n), cv2.IMREAD_UNCHANGED)
                if im is None or im.dtype != np.uint8 or im.ndim != 2:
                    self.fail("-", "-", f"v2 {folder}/{n} 8-bit grey", "uint8 x1",
                              None if im is None else f"{im.dtype} {im.shape}")

    # -- frame level ----------------------------------------------------------------------------
    def check_image(self, im, anns):
        self.stats["frames"] += 1
        F = im.get("frame_index")
        if not isinstance(F, int) or F < 0:
            self.fail(F, "-", "v1 images[].frame_index", "an integer >= 0", F)
            return
        if im.get("id") != F + 1:
            self.fail(F, "-", "v1 image id = frame_index + 1", F + 1, im.get("id"))
        stem = f"{F:06d}"
        if im.get("file_name") not in (f"rgb/{stem}.png", f"rgb/{stem}.jpg"):
            self.fail(F, "-", "v1 file_name", f"rgb/{stem}.png|.jpg", im.get("file_name"))
        for key, name in (("depth_file_name", f"depth/{stem}.png"),
                          ("instances_file_name", f"instances/{stem}.png")):
            if im.get(key) != name:
                self.fail(F, "-", f"v1 {key}", name, im.get(key))
        if not isinstance(im.get("seed"), int):
            self.fail(F, "-", "v1 images[].seed integer", "an integer", im.get("seed"))
        W, H = im.get("width"), im.get("height")
        if not (isinstance(W, int) and isinstance(H, int) and W > 0 and H > 0):
            self.fail(F, "-", "v1 width/height", "positive integers", (W, H))
            return
        cam = im.get("camera", {})
        if not self.check_camera(F, cam) or not self.check_pose(F, im):
            return
        depth_model = im.get("depth_model")
        if depth_model not in DEPTH_MODELS:
            self.fail(F, "-", "v2 images[].depth_model", sorted(DEPTH_MODELS), depth_model)
        self.check_draws(F, im.get("draws"))
        alignment = im.get("depth_alignment", "aligned_to_color")
        if alignment not in ("aligned_to_color", "depth"):
            self.fail(F, "-", "v1 images[].depth_alignment (docs/scene-spec.md)",
                      "aligned_to_color|depth", alignment)
        unit = im.get("depth_unit_m")
        if not is_number(unit) or unit <= 0:
            self.fail(F, "-", "v1 depth_unit_m > 0", "a positive number", unit)
            unit = None

        self.read_png(F, im.get("file_name", ""), "rgb", np.uint8, 3, (W, H))
        inst = self.read_png(F, im.get("instances_file_name", ""), "instances 16-bit", np.uint16,
                             1, (W, H))
        aligned = alignment == "aligned_to_color"
        dcam = im.get("depth_camera", {})
        depth = self.read_png(F, im.get("depth_file_name", ""), "depth 16-bit", np.uint16, 1,
                              (W, H) if aligned else (dcam.get("width"), dcam.get("height")))
        if inst is None:
            return
        ideal = depth_model in (None, "ideal")
        if ideal and not aligned:
            self.fail(F, "-", "v1 ideal depth is on the colour grid", "aligned_to_color",
                      alignment)
        if depth is not None:
            self.check_depth(F, depth, inst, anns, ideal and aligned)
        ideal_depth = depth if ideal and aligned and unit else None

        instances = self.check_instances(F, im, inst)
        by_instance = {}
        for a in anns:
            if a.get("instance_id") in by_instance:
                self.fail(F, a.get("id"), "v1 one annotation per instance", 1,
                          f"two for {a.get('instance_id')}")
            by_instance[a.get("instance_id")] = a
        for iid, e in (instances or {}).items():
            if e.get("category_id") in (FRUIT, PEDUNCLE) and iid not in by_instance:
                self.fail(F, "-", "v2 every fruit and peduncle instance annotated",
                          f"an annotation of instance {iid} (category {e.get('category_id')})",
                          "none")
        for a in anns:
            self.check_annotation(F, im, a, inst, ideal_depth, unit, instances, set(by_instance),
                                  anns)

    def check_camera(self, F, cam):
        if not all(is_number(cam.get(k)) for k in ("fx", "fy", "cx", "cy")) \
                or cam["fx"] <= 0 or cam["fy"] <= 0:
            self.fail(F, "-", "v1 camera fx, fy > 0, cx, cy", "numbers", cam)
            return False
        if cam.get("distortion_model", "none") not in DISTORTION_MODELS:
            self.fail(F, "-", "v1 camera.distortion_model", sorted(DISTORTION_MODELS),
                      cam.get("distortion_model"))
            return False
        coeffs = cam.get("distortion_coeffs", [0] * 5)
        if len(coeffs) != 5 or not all(is_number(c) for c in coeffs):
            self.fail(F, "-", "v1 camera.distortion_coeffs", "5 numbers", coeffs)
            return False
        return True

    def check_pose(self, F, im):
        wfc = np.asarray(im.get("world_from_camera", []), dtype=float)
        if wfc.size != 16:
            self.fail(F, "-", "v1 world_from_camera", "16 numbers", wfc.size)
            return False
        wfc = wfc.reshape(4, 4)
        R = wfc[:3, :3]
        if not (close(R @ R.T, np.eye(3), UNIT) and np.linalg.det(R) > 0
                and close(wfc[3], [0, 0, 0, 1], 0)):
            self.fail(F, "-", "v1 world_from_camera rigid", "[R | t; 0 0 0 1]", wfc.tolist())
        return True

    def check_draws(self, F, draws):
        if not isinstance(draws, dict) or not all(is_number(v) for v in draws.values()):
            self.fail(F, "-", "v2 images[].draws an object of numbers", "{path: number}", draws)
            return
        # Override paths start at a section of the spec (preset draws name keys it leaves out).
        for path in draws:
            if str(path).split(".")[0] not in self.spec_yaml:
                self.fail(F, "-", "v2 images[].draws keys are spec paths",
                          "a section of scene.yaml", path)

    def check_depth(self, F, depth, inst, anns, ideal):
        if (depth == 65535).any():
            self.fail(F, "-", "v2 depth beyond 16 bits written as 0, never saturated",
                      "no 65535 pixel", int((depth == 65535).sum()))
        if not ideal:
            return
        if ((inst == 0) & (depth > 0)).any():
            self.fail(F, "-", "v1 ideal depth 0 where no instance (same pixel grid)", 0,
                      int(((inst == 0) & (depth > 0)).sum()))
        holes = (inst > 0) & (depth == 0)
        annotated = np.isin(inst, [a.get("instance_id") for a in anns])
        # Only an annotated object is surely nearer than 65.535 m; the ground may run out of range.
        if (holes & annotated).any():
            self.fail(F, "-", "v2 ideal depth > 0 on annotated instances", 0,
                      int((holes & annotated).sum()))
        self.stats["zero_depth_unannotated"] += int((holes & ~annotated).sum())

    def check_instances(self, F, im, inst):
        """images[].instances against the map; returns {instance_id: entry} or None (absent)."""
        entries = im.get("instances")
        present = set(np.unique(inst).tolist()) - {0}
        if not isinstance(entries, list):
            self.fail(F, "-", "v2 images[].instances", f"a list of {len(present)} instances",
                      entries)
            return None
        by_id = {}
        for e in entries:
            iid = e.get("instance_id")
            if iid in by_id:
                self.fail(F, "-", "v2 images[].instances ids unique", "once", iid)
            by_id[iid] = e
            if e.get("category_id") not in CATEGORIES:
                self.fail(F, "-", f"v2 instance {iid} category in 1-6", "1..6",
                          e.get("category_id"))
        if set(by_id) != present:
            self.fail(F, "-", "v2 images[].instances = ids in the instance map",
                      f"{len(present)} ids", f"missing {sorted(present - set(by_id))[:8]}, "
                      f"extra {sorted(set(by_id) - present)[:8]}")
        for iid, e in by_id.items():
            if e.get("category_id") == PEDUNCLE:
                # A fruit that shows no pixel is not in the map, and its id is then no other's.
                fruit = by_id.get(e.get("fruit_instance_id"))
                if not isinstance(e.get("fruit_instance_id"), int) or e["fruit_instance_id"] < 1:
                    self.fail(F, "-", f"v2 peduncle instance {iid} has a fruit_instance_id",
                              "an instance id >= 1", e.get("fruit_instance_id"))
                elif fruit is not None and fruit.get("category_id") != FRUIT:
                    self.fail(F, "-", f"v2 peduncle instance {iid}'s fruit has category 1", FRUIT,
                              fruit.get("category_id"))
            elif "fruit_instance_id" in e:
                self.fail(F, "-", f"v2 fruit_instance_id only on peduncles (instance {iid})",
                          "absent", e["fruit_instance_id"])
        return by_id

    @staticmethod
    def own_parts(a, instances):
        """Instance ids a flag-2 ray may hit: the object, a fruit's peduncles, a peduncle's
        fruit. Version 1 has no category per id, so only the object itself."""
        iid = a.get("instance_id")
        if instances is None:
            return {iid}
        e = instances.get(iid, {})
        if e.get("category_id") == PEDUNCLE:
            return {iid, e.get("fruit_instance_id")}
        return {iid} | {p for p, q in instances.items()
                        if q.get("category_id") == PEDUNCLE and q.get("fruit_instance_id") == iid}

    # -- annotation level -----------------------------------------------------------------------
    def check_annotation(self, F, im, a, inst, depth, unit, instances, annotated, anns):
        self.stats["annotations"] += 1
        A = a.get("id")
        W, H = im["width"], im["height"]
        cid, iid = a.get("category_id"), a.get("instance_id")
        if cid not in self.categories:
            self.fail(F, A, "v1 category_id is a category", sorted(self.categories), cid)
        if a.get("iscrowd") != 0:
            self.fail(F, A, "v1 iscrowd", 0, a.get("iscrowd"))
        if not isinstance(iid, int) or not 1 <= iid <= 65535:
            self.fail(F, A, "v1 instance_id in 1..65535", "1..65535", iid)
            return
        if instances is not None and iid in instances \
                and instances[iid].get("category_id") != cid:
            self.fail(F, A, "v2 category_id = images[].instances category",
                      instances[iid].get("category_id"), cid)

        seg = a.get("segmentation", {})
        if seg.get("size") != [H, W]:
            self.fail(F, A, "v1 segmentation.size", [H, W], seg.get("size"))
            return
        truth = inst == iid
        try:
            mask = rle_decode(seg)
            if not np.array_equal(mask, truth):
                self.fail(F, A, "v1 segmentation = instances == instance_id",
                          f"{int(truth.sum())} px",
                          f"{int(mask.sum())} px, {int((mask != truth).sum())} differ")
        except (ValueError, AttributeError, TypeError) as e:
            self.fail(F, A, "v1 segmentation decodes", "compressed COCO RLE", e)
        area = int(truth.sum())
        if a.get("area") != area:
            self.fail(F, A, "v1 area = visible pixel count", area, a.get("area"))
        bbox = mask_bbox(truth)
        if bbox is None:
            self.r.note(self.spec, f"frame {F} annotation {A}: empty visible mask "
                        f"(bbox {a.get('bbox')})")
        elif a.get("bbox") != bbox:
            self.fail(F, A, "v1 bbox = tight box of the mask", bbox, a.get("bbox"))
        self.check_amodal(F, A, a, W, H)

        names = KEYPOINT_NAMES.get(cid)
        if names is None:
            return
        kp = a.get("keypoints", [])
        if len(kp) != 3 * len(names):
            self.fail(F, A, "v1 keypoints length", 3 * len(names), len(kp))
            return
        labelled = sum(1 for f in kp[2::3] if f > 0)
        if a.get("num_keypoints") != labelled:
            self.fail(F, A, "v1 num_keypoints = flags > 0", labelled, a.get("num_keypoints"))
        if cid == FRUIT:
            points = self.check_fruit(F, A, a, im)
        else:
            points = self.check_peduncle(F, A, a, instances, anns)
        parts = self.own_parts(a, instances)
        for k, name in enumerate(names):
            self.check_keypoint(F, A, name, kp[3 * k:3 * k + 3], points.get(name), im, inst,
                                depth, unit, parts, annotated, instances is None)

    def check_amodal(self, F, A, a, W, H):
        box, area = a.get("bbox"), a.get("area")
        amodal, area_amodal = a.get("bbox_amodal"), a.get("area_amodal")
        if not (isinstance(amodal, list) and len(amodal) == 4
                and all(isinstance(v, int) for v in amodal)):
            self.fail(F, A, "v1 bbox_amodal", "[x, y, w, h] integers", amodal)
            return
        x, y, w, h = amodal
        if x < 0 or y < 0 or x + w > W or y + h > H or w < 0 or h < 0:
            self.fail(F, A, "v1 bbox_amodal clipped to the image", f"inside {W}x{H}", amodal)
        if isinstance(box, list) and len(box) == 4 and area:
            bx, by, bw, bh = box
            if not (x <= bx and y <= by and bx + bw <= x + w and by + bh <= y + h):
                self.fail(F, A, "v1 bbox_amodal contains bbox", f"around {box}", amodal)
        if not isinstance(area_amodal, int):
            self.fail(F, A, "v2 area_amodal present (integer)", "an integer", area_amodal)
            return
        if not isinstance(area, int) or area > area_amodal or area_amodal > w * h:
            self.fail(F, A, "v2 area <= area_amodal <= bbox_amodal w*h",
                      f"{area} <= a <= {w * h}", area_amodal)
        vf = a.get("visib_fract")
        expected = area / area_amodal if area_amodal else None
        if not is_number(vf) or expected is None or abs(vf - expected) > EXACT:
            self.fail(F, A, "v2 visib_fract = area / area_amodal", expected, vf)

    def check_fruit(self, F, A, a, im):
        stem, tip = a.get("stem_cam"), a.get("tip_cam")
        if not (isinstance(stem, list) and isinstance(tip, list) and len(stem) == len(tip) == 3):
            self.fail(F, A, "v1 stem_cam, tip_cam", "3 numbers each", (stem, tip))
            return {}
        s2t = normalized(np.subtract(tip, stem))
        if not close(a.get("stem_to_tip"), s2t, UNIT):
            self.fail(F, A, "v1 stem_to_tip = normalize(tip_cam - stem_cam)", s2t.tolist(),
                      a.get("stem_to_tip"))
        world = np.asarray(im["world_from_camera"], dtype=float).reshape(4, 4)[:3, :3] @ s2t
        if not close(a.get("stem_to_tip_world"), world, UNIT):
            self.fail(F, A, "v1 stem_to_tip_world = world_from_camera rotation x stem_to_tip",
                      world.tolist(), a.get("stem_to_tip_world"))
        az, el = azimuth_elevation_deg(s2t)
        got = a.get("azimuth_deg")
        if not (is_number(got) and -180 < got <= 180 and abs(got - az) <= UNIT):
            self.fail(F, A, "v1 azimuth_deg = deg(atan2(v.x, -v.z)) in (-180, 180]", az, got)
        got = a.get("elevation_deg")
        if not (is_number(got) and abs(got - el) <= UNIT):
            self.fail(F, A, "v1 elevation_deg = deg(asin(-v.y))", el, got)
        R = np.asarray(a.get("cam_R_m2c", []), dtype=float)
        if R.size != 9:
            self.fail(F, A, "v1 cam_R_m2c", "9 numbers", R.size)
        else:
            R = R.reshape(3, 3)
            if not close(R @ R.T, np.eye(3), UNIT) or np.linalg.det(R) < 0:
                self.fail(F, A, "v1 cam_R_m2c orthonormal, det +1", "R R^T = I",
                          (R @ R.T).round(12).tolist())
            if not close(R[:, 2], s2t, UNIT):
                self.fail(F, A, "v1 cam_R_m2c third column = stem_to_tip", s2t.tolist(),
                          R[:, 2].tolist())
            self.check_model_box(F, A, a, R, {"stem": stem, "tip": tip})
        if not isinstance(a.get("fruit"), dict):
            self.fail(F, A, "v1 fruit object", "an object", a.get("fruit"))
        return {"stem": stem, "tip": tip}

    def check_model_box(self, F, A, a, R, points):
        """The model origin is the 3D box's centre: stem and tip, taken into the model frame by
        cam_R_m2c and cam_t_m2c (mm), lie in the box (model_size_m, docs' key, when present),
        within 1 µm: the tip is an extreme vertex, on the box, and the written rotation and
        translation carry float rounding."""
        t = np.asarray(a.get("cam_t_m2c", []), dtype=float)
        size = a.get("model_size_m")
        if t.size != 3 or not (isinstance(size, list) and len(size) == 3):
            return
        half_mm = np.asarray(size) * 500
        for name, p in points.items():
            m = R.T @ (np.asarray(p) * 1000 - t)
            if (np.abs(m) > half_mm + 1e-3).any():
                self.fail(F, A, f"v1 {name} inside the model box about cam_t_m2c (mm)",
                          f"|m| <= {half_mm.round(6).tolist()}", m.round(6).tolist())

    def check_peduncle(self, F, A, a, instances, anns):
        # Absent exactly when the fruit shows no pixel (so has no annotation and no map id).
        fruit_id = (instances or {}).get(a.get("instance_id"), {}).get("fruit_instance_id")
        fruit_ann = next((b for b in anns if b.get("id") == a.get("fruit_annotation_id")), None)
        if "fruit_annotation_id" not in a and instances is not None:
            if fruit_id in instances:
                self.fail(F, A, "v2 fruit_annotation_id absent only when the fruit shows no pixel",
                          "absent from images[].instances", fruit_id)
        elif fruit_ann is None or fruit_ann.get("category_id") != FRUIT:
            self.fail(F, A, "v2 fruit_annotation_id names a fruit annotation of the image",
                      "a fruit annotation id", a.get("fruit_annotation_id"))
        elif instances is not None:
            want = instances.get(a.get("instance_id"), {}).get("fruit_instance_id")
            if fruit_ann.get("instance_id") != want:
                self.fail(F, A, "v2 fruit_annotation_id's instance = fruit_instance_id", want,
                          fruit_ann.get("instance_id"))
        calyx, pick, axis = a.get("calyx_cam"), a.get("picking_point_cam"), a.get("peduncle_axis")
        offset = a.get("picking_offset_m")
        if not all(isinstance(v, list) and len(v) == 3 for v in (calyx, pick, axis)) \
                or not is_number(offset) or offset < 0:
            self.fail(F, A, "v2 calyx_cam, picking_point_cam, peduncle_axis, picking_offset_m",
                      "3 numbers each, offset >= 0", (calyx, pick, axis, offset))
            return {}
        axis = np.asarray(axis, dtype=float)
        if abs(np.linalg.norm(axis) - 1) > UNIT:
            self.fail(F, A, "v2 peduncle_axis unit", 1.0, float(np.linalg.norm(axis)))
        end = a.get("end_cam")   # not in DATASET.md: checked where a version writes it
        if end is not None and not close(axis, normalized(np.subtract(end, calyx)), UNIT):
            self.fail(F, A, "v2 peduncle_axis = normalize(end_cam - calyx_cam)",
                      normalized(np.subtract(end, calyx)).tolist(), axis.tolist())
        along = np.subtract(pick, calyx)
        if np.linalg.norm(along) > offset + UNIT:
            self.fail(F, A, "v2 |picking_point_cam - calyx_cam| <= picking_offset_m (on the stalk)",
                      f"<= {offset}", float(np.linalg.norm(along)))
        elif offset > 0 and np.dot(along, axis) <= 0:
            self.fail(F, A, "v2 picking point lies from the calyx towards the end",
                      "dot(pick - calyx, axis) > 0", float(np.dot(along, axis)))
        # A curved stalk moves the point off the straight line: reported, not failed.
        dev = float(np.linalg.norm(np.asarray(calyx) + offset * axis - pick))
        self.stats["max_pick_dev_m"] = max(self.stats["max_pick_dev_m"], dev)
        return {"calyx": calyx, "picking_point": pick, "end": end}

    def check_keypoint(self, F, A, name, uvf, point, im, inst, depth, unit, parts, annotated,
                       v1):
        self.stats["keypoints"] += 1
        W, H = im["width"], im["height"]
        u, v, f = uvf
        if f not in (0, 1, 2):
            self.fail(F, A, f"v1 {name} flag in 0, 1, 2", "0|1|2", f)
            return
        if point is None:           # a stalk's end without end_cam: its (u, v) as given
            uv = (u, v) if f else None
        else:
            uv = project(im["camera"], point)
            if near_border(uv, W, H):
                return
            if inside(uv, W, H) != (f > 0):
                self.fail(F, A, f"v1 {name} flag 0 iff outside the image",
                          f"{'>0' if inside(uv, W, H) else 0} (projects to {uv})", f)
                return
            if f == 0:
                if (u, v) != (0, 0):
                    self.fail(F, A, f"v1 {name} outside: u = v = 0", (0, 0), (u, v))
                return
            err = max(abs(u - uv[0]) / max(1.0, abs(uv[0])), abs(v - uv[1]) / max(1.0, abs(uv[1])))
            self.stats["max_px_rel"] = max(self.stats["max_px_rel"], err)
            if err > PIXEL_REL:
                self.fail(F, A, f"v1 {name} (u, v) = projection of its _cam point", uv, (u, v))
        if not inside(uv, W, H):
            return
        c, r = int(round(uv[0])), int(round(uv[1]))
        rows, cols = slice(max(r - 1, 0), r + 2), slice(max(c - 1, 0), c + 2)
        window = inst[rows, cols]
        # A stalk is often thinner than a pixel, which pixel centres then sample sparsely: its
        # keypoints may find their own pixels two away.
        reach = 2 if name in PEDUNCLE_KEYPOINTS else 1
        seen = set(np.unique(inst[max(r - reach, 0):r + reach + 1,
                                  max(c - reach, 0):c + reach + 1]).tolist())
        if f == 2 and not seen & parts:
            if v1 and seen - annotated - {0}:
                self.stats["flag2_v1_unknown"] += 1   # may be its peduncle: v1 has no ids for it
            else:
                self.stats["flag2_not_own"] += 1
                self.fail(F, A, f"v2 {name} flag 2: the instance map shows the object or its "
                          f"parts (within {reach} px)", sorted(parts), sorted(seen))
            return
        if depth is None or point is None:
            return
        # Ideal depth is the first hit's z at each pixel centre: the distance along the ray from
        # the point to the hit is |z_pixel - z_point| * |p| / z_point. The keypoint's ray lies
        # between the 3x3's centres, so both rules leave FLAG_SLACK_M (and a depth unit).
        own = np.isin(window, list(parts))
        along = np.abs(depth[rows, cols] * unit - point[2]) * np.linalg.norm(point) / point[2]
        if f == 2:
            self.stats["flag2_depth_checked"] += 1
            if along[own].min() > FLAG_HIT_M + FLAG_SLACK_M + unit:
                self.fail(F, A, f"v2 {name} flag 2: (ideal depth) its own surface within 5 mm "
                          "along the ray", f"<= {FLAG_HIT_M * 1000} mm in the 3x3",
                          f"{along[own].min() * 1000:.2f} mm")
        elif own.all() and along.max() < FLAG_HIT_M - FLAG_SLACK_M - unit:
            self.stats["flag1_own_surface"] += 1
            self.fail(F, A, f"v2 {name} flag 1 but (ideal depth) every 3x3 pixel is its own "
                      "surface within 5 mm of the point", 2,
                      f"1 (the 3x3 lies {along.max() * 1000:.2f} mm or nearer along the ray)")


# ---------------------------------------------------------------------------------------------
# Rendering and comparisons between datasets

def render(binary, spec, out, frames, *extra):
    r = subprocess.run([binary, "render", spec, "-o", out, "-n", str(frames), "--threads", "2",
                        "-q", *extra], env=dict(os.environ, SOURCE_DATE_EPOCH="0"),
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"dataset_v2_reader: render {spec} {' '.join(extra)}: exit {r.returncode}\n"
                 f"{r.stderr}")


def write_spec(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def load(out):
    with open(os.path.join(out, "annotations.json")) as f:
        return json.load(f)


def compare_labels(report, label, a_out, b_out, what):
    """The frames of b_out against the same frames of a_out: image ids, every annotation key and
    the instance maps are equal. `what` names the rule."""
    a, b = load(a_out), load(b_out)
    a_images = {im["frame_index"]: im for im in a["images"]}
    for bim in b["images"]:
        F = bim["frame_index"]
        aim = a_images.get(F)
        if aim is None:
            report.fail(label, F, "-", what, "the frame in both", "missing")
            continue
        if aim["id"] != bim["id"]:
            report.fail(label, F, "-", f"{what}: image id", aim["id"], bim["id"])
        a_anns = {x["id"]: x for x in a["annotations"] if x["image_id"] == aim["id"]}
        b_anns = {x["id"]: x for x in b["annotations"] if x["image_id"] == bim["id"]}
        if sorted(a_anns) != sorted(b_anns):
            report.fail(label, F, "-", f"{what}: annotation ids", sorted(a_anns), sorted(b_anns))
        for aid in sorted(set(a_anns) & set(b_anns)):
            x, y = a_anns[aid], b_anns[aid]
            fx, fy = x.get("keypoints", [])[2::3], y.get("keypoints", [])[2::3]
            if fx != fy:
                report.fail(label, F, aid, f"{what}: keypoint flags", fx, fy)
            for key in sorted(set(x) | set(y)):
                if x.get(key) != y.get(key) and (key != "keypoints" or fx == fy):
                    report.fail(label, F, aid, f"{what}: {key}", str(x.get(key))[:80],
                                str(y.get(key))[:80])
        ia = cv2.imread(os.path.join(a_out, aim["instances_file_name"]), cv2.IMREAD_UNCHANGED)
        ib = cv2.imread(os.path.join(b_out, bim["instances_file_name"]), cv2.IMREAD_UNCHANGED)
        if ia is None or ib is None or ia.shape != ib.shape or not np.array_equal(ia, ib):
            report.fail(label, F, "-", f"{what}: instance map", "identical",
                        "unreadable or resized" if ia is None or ib is None or ia.shape != ib.shape
                        else f"{int((ia != ib).sum())} px differ")


def check_dataset(report, out, label, frames=None):
    c = Checker(out, label, report, frames)
    c.run()
    s = c.stats
    report.note(label, f"{s['frames']} frames, {s['annotations']} annotations, "
                f"{s['keypoints']} keypoints; max keypoint error {s['max_px_rel']:.1e} (relative); "
                f"flag-2 keypoints whose 3x3 shows no own part: {s['flag2_not_own']} "
                f"(v1, an unannotated id there: {s['flag2_v1_unknown']}); ideal depth: flag-2 "
                f"keypoints checked {s['flag2_depth_checked']}, flag-1 keypoints on their own "
                f"surface {s['flag1_own_surface']}, zero-depth pixels on unannotated instances "
                f"{s['zero_depth_unannotated']}; max |calyx + offset*axis - picking_point| "
                f"{s['max_pick_dev_m']:.1e} m")


def render_and_check(binary, report):
    binary = os.path.realpath(binary)
    demo, foliage, realsense = (os.path.join(SCENES, n)
                                for n in ("demo.yaml", "foliage.yaml", "realsense.yaml"))
    with tempfile.TemporaryDirectory(prefix="berrysynth-v2reader.") as tmp:
        def out(name):
            return os.path.join(tmp, name)

        # Coefficients strong enough that the two models' projections differ by > 1e-6 px.
        lens = ("camera:\n"
                "  intrinsics: {{width: 640, height: 480, fx: 616, fy: 616, cx: 322.5, cy: 236.5,\n"
                "    distortion_model: {model},\n"
                "    distortion_coeffs: [0.09, -0.04, 0.008, -0.006, 0.01]}}\n"
                "  look_at: {{eye: [0, -0.32, 0.18], target: [0, 0, 0.1]}}\n")
        specs = {"demo.yaml": (demo, FRAMES), "foliage.yaml": (foliage, FRAMES),
                 "realsense.yaml": (realsense, FRAMES)}
        for name, spec in (("realsense.yaml", realsense), ("foliage.yaml", foliage)):
            specs[f"{name}+depth_noise=none"] = (write_spec(
                out(f"{name}.ideal.yaml"), f"include: {spec}\nsensor: {{depth_noise: none}}\n"),
                FRAMES)
        specs["realsense.yaml+active_stereo"] = (write_spec(
            out("realsense.active.yaml"), f"include: {realsense}\n"
            "sensor: {depth_noise: active_stereo}\noutput: {ir_images: true}\n"), FRAMES)
        for model in ("brown_conrady", "inverse_brown_conrady"):
            specs[f"demo.yaml+{model}"] = (write_spec(
                out(f"{model}.yaml"), f"include: {demo}\n" + lens.format(model=model)), 1)
        for label, (spec, n) in specs.items():
            render(binary, spec, out(label), n)
            check_dataset(report, out(label), label, frames=range(n))
        render(binary, demo, out("shard"), FRAMES, "--shard", f"1/{FRAMES}")
        check_dataset(report, out("shard"), "demo.yaml --shard 1/2", frames=[1])
        compare_labels(report, "demo.yaml --shard 1/2", out("demo.yaml"), out("shard"),
                       "v1 ids stable (a shard = the whole run)")
        for name in ("realsense.yaml", "foliage.yaml", "realsense.yaml+active_stereo"):
            ideal = name.split("+")[0] + "+depth_noise=none"
            compare_labels(report, f"{name} vs depth_noise=none", out(ideal), out(name),
                           "v2 labels and flags do not depend on the depth model")
        for folder in ("ir_left", "ir_right"):
            if not os.path.isdir(out(f"realsense.yaml+active_stereo/{folder}")):
                report.fail("realsense.yaml+active_stereo", "-", "-", f"v2 output.ir_images writes {folder}/",
                            "the folder", "none")


# ---------------------------------------------------------------------------------------------
# Self-test: a hand-made 6x6 version-2 folder, then broken copies of it.

DELETE = object()


def synthetic(out, edits=None):
    """One fruit (instance 1), its peduncle (2) and the ground (3) on a 6x6 image (the smallest
    with a 3x3 of fruit around the stem and a 3x3 of ground around the tip):
         v0: 3 3 2 3 3 3    the stalk goes up (-y) from the calyx and leaves the image;
         v1: 3 1 1 1 3 3    the fruit's amodal silhouette also covers (4, 2), hidden by ground;
         v2: 3 1 1 1 3 3    the stem at (2.1, 2) is on the fruit's surface (ideal depth): flag 2;
         v3: 3 1 1 1 3 3    the tip at (5, 5) is behind the ground: flag 1
         v4: 3 3 3 3 3 3
         v5: 3 3 3 3 3 3
    `edits` maps paths into {"coco", "inst", "depth"} ("coco.annotations.0.area") to the value
    to put there (DELETE: remove the key; a function: of the files) before they are written."""
    f, c, z = 6.0, 2.5, 0.3
    inst = np.full((6, 6), 3, dtype=np.uint16)
    inst[1:4, 1:4], inst[0, 2] = 1, 2

    def at(u, v, depth):
        return [(u - c) / f * depth, (v - c) / f * depth, depth]

    camera = {"name": "test", "fx": f, "fy": f, "cx": c, "cy": c, "distortion_model": "none",
              "distortion_coeffs": [0.0] * 5}
    stem, tip = at(2.1, 2.0, z), at(5.0, 5.0, 0.31)
    s2t = normalized(np.subtract(tip, stem))
    x = normalized(np.cross([0.0, 1.0, 0.0], s2t))
    R = np.column_stack([x, np.cross(s2t, x), s2t])
    az, el = azimuth_elevation_deg(s2t)
    calyx, axis, offset = at(2.0, 0.6, z), np.array([0.0, -1.0, 0.0]), 0.01
    pick, end = np.add(calyx, offset * axis), np.add(calyx, 0.1 * axis)
    uv = {k: list(project(camera, p))
          for k, p in (("stem", stem), ("tip", tip), ("calyx", calyx), ("pick", pick))}

    def seg(iid):
        return {"size": [6, 6], "counts": rle_string(mask_counts(inst == iid))}

    spec = b"seed: 1\nlights: [{type: point, position: [0, 0, 0], intensity: {uniform: [2, 3]}}]\n"
    categories = [{"id": 1, "name": "strawberry", "supercategory": "fruit",
                   "keypoints": ["stem", "tip"], "skeleton": [[1, 2]]},
                  {"id": 2, "name": "plant", "supercategory": "foliage"},
                  {"id": 3, "name": "peduncle", "supercategory": "fruit",
                   "keypoints": ["calyx", "picking_point", "end"], "skeleton": [[1, 2], [2, 3]]},
                  {"id": 4, "name": "flower", "supercategory": "flower"},
                  {"id": 5, "name": "ground", "supercategory": "background"},
                  {"id": 6, "name": "other", "supercategory": "other"}]
    image = {"id": 1, "file_name": "rgb/000000.png", "width": 6, "height": 6,
             "depth_file_name": "depth/000000.png", "depth_unit_m": 0.001, "depth_model": "ideal",
             "instances_file_name": "instances/000000.png", "frame_index": 0, "seed": 7,
             "camera": camera, "world_from_camera": np.eye(4).reshape(-1).tolist(),
             "draws": {"lights.0.intensity": 2.5},
             "instances": [{"instance_id": 1, "category_id": 1},
                           {"instance_id": 2, "category_id": 3, "fruit_instance_id": 1},
                           {"instance_id": 3, "category_id": 5}]}
    fruit = {"id": 1, "image_id": 1, "category_id": 1, "iscrowd": 0, "instance_id": 1,
             "segmentation": seg(1), "area": 9, "bbox": [1, 1, 3, 3], "bbox_amodal": [1, 1, 4, 3],
             "area_amodal": 10, "visib_fract": 0.9,
             "keypoints": [*uv["stem"], 2, *uv["tip"], 1], "num_keypoints": 2,
             "stem_to_tip": s2t.tolist(), "stem_to_tip_world": s2t.tolist(), "azimuth_deg": az,
             "elevation_deg": el, "stem_cam": stem, "tip_cam": tip,
             "cam_R_m2c": R.reshape(-1).tolist(), "cam_t_m2c": [0.0, 0.0, 300.0],
             "asset": "procedural:0", "fruit": {"width_m": 0.03}}
    peduncle = {"id": 2, "image_id": 1, "category_id": 3, "iscrowd": 0, "instance_id": 2,
                "segmentation": seg(2), "area": 1, "bbox": [2, 0, 1, 1],
                "bbox_amodal": [2, 0, 1, 1], "area_amodal": 1, "visib_fract": 1.0,
                "keypoints": [*uv["calyx"], 2, *uv["pick"], 2, 0, 0, 0], "num_keypoints": 2,
                "fruit_annotation_id": 1, "picking_offset_m": offset,
                "peduncle_axis": axis.tolist(), "calyx_cam": calyx,
                "picking_point_cam": pick.tolist(), "end_cam": end.tolist()}
    coco = {"info": {"description": "self-test", "version": "0", "format_version": 2,
                     "generator": "berrysynth test", "date_created": "1970-01-01T00:00:00Z",
                     "seed": 1, "scene_spec_sha256": hashlib.sha256(spec).hexdigest()},
            "licenses": [{"id": 1, "name": "test", "url": ""}], "categories": categories,
            "images": [image], "annotations": [fruit, peduncle]}
    files = {"coco": coco, "inst": inst, "depth": np.where(inst == 3, 400, 300).astype(np.uint16)}
    for path, value in (edits or {}).items():
        *parents, last = [int(k) if k.isdigit() else k for k in path.split(".")]
        target = files
        for k in parents:
            target = target[k]
        if value is DELETE:
            del target[last]
        else:
            target[last] = value(files) if callable(value) else value
    for folder in ("rgb", "depth", "instances"):
        os.makedirs(os.path.join(out, folder), exist_ok=True)
    cv2.imwrite(os.path.join(out, "rgb", "000000.png"), np.zeros((6, 6, 3), np.uint8))
    cv2.imwrite(os.path.join(out, "depth", "000000.png"), files["depth"])
    cv2.imwrite(os.path.join(out, "instances", "000000.png"), files["inst"])
    with open(os.path.join(out, "scene.yaml"), "wb") as fp:
        fp.write(spec)
    with open(os.path.join(out, "annotations.json"), "w") as fp:
        json.dump(files["coco"], fp)


FRUIT_ANN, PEDUNCLE_ANN, IMAGE = "coco.annotations.0", "coco.annotations.1", "coco.images.0"


def azimuth_from_plus_z(files):
    v = files["coco"]["annotations"][0]["stem_to_tip"]
    return math.degrees(math.atan2(v[0], v[2]))


MUTATIONS = [  # (what is broken, the rule that must catch it, edits)
    ("a flipped instance pixel", "v1 segmentation = instances", {"inst.4.4": 1}),
    ("visib_fract off by 1e-9", "v2 visib_fract", {f"{FRUIT_ANN}.visib_fract": 0.9 + 1e-9}),
    ("area_amodal missing", "v2 area_amodal present", {f"{FRUIT_ANN}.area_amodal": DELETE}),
    ("stem u moved 1e-3 px", "v1 stem (u, v) = projection",
     {f"{FRUIT_ANN}.keypoints.0": lambda fs: fs["coco"]["annotations"][0]["keypoints"][0] + 1e-3}),
    ("tip flagged 2 behind the ground", "v2 tip flag 2", {f"{FRUIT_ANN}.keypoints.5": 2}),
    ("stem flagged 1 on its own surface", "v2 stem flag 1 but", {f"{FRUIT_ANN}.keypoints.2": 1}),
    ("stem flagged 2 with its surface 8 mm nearer", "v2 stem flag 2: (ideal depth)",
     {"depth": lambda fs: np.where(fs["inst"] == 1, 292, fs["depth"]).astype(np.uint16)}),
    ("end flagged 1 outside", "v1 end flag 0 iff outside", {f"{PEDUNCLE_ANN}.keypoints.8": 1}),
    ("azimuth from +z", "v1 azimuth_deg", {f"{FRUIT_ANN}.azimuth_deg": azimuth_from_plus_z}),
    ("format_version 1", "v2 info.format_version", {"coco.info.format_version": 1}),
    ("category 6 missing", "v2 categories ids", {"coco.categories.5": DELETE}),
    ("ground left out of images[].instances", "v2 images[].instances = ids",
     {f"{IMAGE}.instances.2": DELETE}),
    ("fruit_instance_id on the fruit", "v2 fruit_instance_id only on peduncles",
     {f"{IMAGE}.instances.0.fruit_instance_id": 1}),
    ("peduncle's fruit_annotation_id names itself", "v2 fruit_annotation_id names a fruit",
     {f"{PEDUNCLE_ANN}.fruit_annotation_id": 2}),
    ("annotation category differs from its instance's", "v2 category_id = images[].instances",
     {f"{IMAGE}.instances.0.category_id": 4}),
    ("picking point past the offset", "v2 |picking_point_cam - calyx_cam|",
     {f"{PEDUNCLE_ANN}.picking_offset_m": 0.009}),
    ("peduncle_axis reversed", "v2 peduncle_axis = normalize(end_cam",
     {f"{PEDUNCLE_ANN}.peduncle_axis": [0.0, 1.0, 0.0]}),
    ("depth_model unknown", "v2 images[].depth_model", {f"{IMAGE}.depth_model": "tof"}),
    ("draws holds a string", "v2 images[].draws an object", {f"{IMAGE}.draws.x": "a"}),
    ("draws names no spec section", "v2 images[].draws keys",
     {f"{IMAGE}.draws": lambda fs: {**fs["coco"]["images"][0]["draws"], "light.0.intensity": 2}}),
    ("a hole in ideal depth on the fruit", "v2 ideal depth > 0", {"depth.3.1": 0}),
    ("a saturated depth pixel", "v2 depth beyond 16 bits", {"depth.5.5": 65535}),
    ("annotation id 0", "v1 annotation id >= 1", {f"{PEDUNCLE_ANN}.id": 0}),
]


def self_test():
    failures = []
    # DATASET.md's test vectors.
    for s, counts in (("255", [2, 5, 5]), ("PeQ3U1fYZ6PO", [100000, 37, 207158, 5])):
        if rle_counts(s) != counts or rle_string(counts) != s:
            failures.append(f"{s!r} <-> {counts}: decodes to {rle_counts(s)}, "
                            f"{counts} encodes to {rle_string(counts)!r}")
    m = np.array([[0, 1, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]], dtype=bool)  # the 4x3 example
    if mask_counts(m) != [2, 5, 5] or not np.array_equal(
            rle_decode({"size": [4, 3], "counts": "255"}), m):
        failures.append("the 4x3 test mask does not round-trip")
    # DATASET.md's angles: 0 at the camera, +90 right, 180 away; elevation +90 up in the image.
    for vec, want in (([0, 0, -1], (0, 0)), ([1, 0, 0], (90, 0)), ([0, 0, 1], (180, 0)),
                      ([0, -1, 0], (0, 90))):
        if not close(azimuth_elevation_deg(vec), want, 1e-12):
            failures.append(f"azimuth/elevation of {vec}: {azimuth_elevation_deg(vec)}, not {want}")
    with tempfile.TemporaryDirectory(prefix="berrysynth-v2reader-self.") as tmp:
        good = os.path.join(tmp, "good")
        synthetic(good)
        r = Report()
        Checker(good, "self-test", r).run()
        failures += [f"the correct folder fails: {e}" for e in r.errors]
        for k, (name, rule, edits) in enumerate(MUTATIONS):
            bad = os.path.join(tmp, f"bad{k}")
            synthetic(bad, edits)
            r = Report()
            Checker(bad, name, r).run()
            if not any(f": {rule}" in e for e in r.errors):
                failures.append(f"{name}: not caught by '{rule}' (got {r.errors or 'nothing'})")
        # The comparison of a noisy and an ideal-depth run sees one changed flag.
        flipped = os.path.join(tmp, "flipped")
        synthetic(flipped, {f"{FRUIT_ANN}.keypoints.5": 2})
        r = Report()
        compare_labels(r, "self-test", good, flipped, "flags")
        if not any("flags: keypoint flags" in e for e in r.errors):
            failures.append(f"compare_labels misses a changed flag (got {r.errors or 'nothing'})")
    for f in failures:
        print(f"self-test: {f}")
    print(f"dataset_v2_reader --self-test: {'FAILED' if failures else 'ok'} "
          f"({len(MUTATIONS)} broken folders, {len(failures)} problems)")
    return 1 if failures else 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("binary", nargs="?", help="berrysynth binary: render and check small datasets")
    p.add_argument("--dataset", help="check this existing dataset folder instead")
    p.add_argument("--self-test", action="store_true", help="check the reader on hand-made folders")
    args = p.parse_args()
    if args.self_test:
        return self_test()
    if bool(args.binary) == bool(args.dataset):
        p.error("give BERRYSYNTH or --dataset DIR (one of them)")
    report = Report()
    if args.dataset:
        check_dataset(report, args.dataset, os.path.basename(os.path.normpath(args.dataset)))
    else:
        render_and_check(args.binary, report)
    for line in report.notes:
        print(f"info: {line}")
    for line in report.errors:
        print(line)
    v1 = sum(1 for e in report.errors if ": v1 " in e)
    print(f"dataset_v2_reader: {len(report.errors)} disagreements (version-1 rules: {v1}, "
          f"version-2 rules: {len(report.errors) - v1})")
    return 1 if report.errors else 0


if __name__ == "__main__":
    sys.exit(main())
