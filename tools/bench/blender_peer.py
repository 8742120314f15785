# The peer figure of issue 7: a frame exported by `berrysynth export-frame` rendered with Blender's
# Cycles (CPU, 16 samples, no denoising) with the depth (Z) and object-index passes, the outputs
# berrysynth writes. Prints one JSON line with the median seconds per frame over F renders of the
# same scene. Run through tools/bench/blender-peer, or:
#   blender -b --factory-startup --python tools/bench/blender_peer.py -- DIR [--frames F] [--png OUT.png]
import argparse
import json
import math
import os
import statistics
import sys
import time

import bpy
from mathutils import Matrix, Vector


def parse_args():
    parser = argparse.ArgumentParser(prog="blender_peer.py")
    parser.add_argument("dir", help="folder written by berrysynth export-frame")
    parser.add_argument("--frames", type=int, default=3, help="renders to time")
    parser.add_argument("--png", help="also save the last render here")
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def make_material(instance):
    material = bpy.data.materials.new(f"instance_{instance['id']}")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    bsdf = nodes["Principled BSDF"]
    color = nodes.new("ShaderNodeVertexColor")  # "Color Attribute": the PLY's vertex colours
    material.node_tree.links.new(color.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Roughness"].default_value = instance["roughness"]
    bsdf.inputs["Specular"].default_value = instance["specular"] / 0.08  # Principled: 0.5 is F0 0.04
    return material


def import_instances(folder, frame):
    for instance in frame["instances"]:
        bpy.ops.import_mesh.ply(filepath=os.path.join(folder, instance["mesh"]))
        obj = bpy.context.selected_objects[0]
        obj.pass_index = instance["id"]  # the IndexOB pass then matches berrysynth's instance ids
        obj.data.polygons.foreach_set("use_smooth", [True] * len(obj.data.polygons))
        obj.data.materials.append(make_material(instance))


def set_camera(scene, frame):
    k = frame["camera"]
    data = bpy.data.cameras.new("camera")
    # The larger side fits the sensor, so focal length and shift are both in units of it.
    size = max(k["width"], k["height"])
    data.sensor_fit = "HORIZONTAL" if k["width"] >= k["height"] else "VERTICAL"
    data.sensor_width = data.sensor_height = 36.0
    data.lens = (k["fx"] if k["width"] >= k["height"] else k["fy"]) * 36.0 / size
    # Principal point off the image centre; berrysynth's pixel centres start at 0, so the centre
    # is (w - 1) / 2. Blender's shift moves the image window right and up.
    data.shift_x = ((k["width"] - 1) / 2 - k["cx"]) / size
    data.shift_y = (k["cy"] - (k["height"] - 1) / 2) / size
    data.clip_start = 0.01
    camera = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(camera)
    # OpenCV camera (x right, y down, z forward) to Blender's (x right, y up, looking down -z).
    camera.matrix_world = Matrix(frame["world_from_camera"]) @ Matrix.Diagonal((1, -1, -1, 1))
    scene.camera = camera
    scene.render.resolution_x = k["width"]
    scene.render.resolution_y = k["height"]
    scene.render.resolution_percentage = 100


def add_lights(scene, frame):
    for i, light in enumerate(frame["lights"]):
        radiance = Vector(light["radiance"])
        strength = max(radiance)
        if light["type"] == "directional":
            data = bpy.data.lights.new(f"light_{i}", "SUN")
            data.energy = strength  # irradiance; a white diffuse surface facing the sun shows it
            data.angle = 0.0
        else:
            data = bpy.data.lights.new(f"light_{i}", "POINT")
            data.energy = strength * 4 * math.pi  # watts over the sphere: radiance / r^2 at r
            data.shadow_soft_size = 0.0
        data.color = radiance / strength if strength > 0 else (1, 1, 1)
        obj = bpy.data.objects.new(f"light_{i}", data)
        scene.collection.objects.link(obj)
        if light["type"] == "directional":
            obj.rotation_euler = Vector(light["direction"]).to_track_quat("-Z", "Y").to_euler()
        else:
            obj.location = light["position"]


def set_world(scene, frame):
    # The camera sees the background colour; everything else is lit by berrysynth's hemisphere
    # ambient, sky colour above the horizon (world +z) and ground colour below.
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    tree = world.node_tree
    nodes, links = tree.nodes, tree.links
    coords = nodes.new("ShaderNodeTexCoord")
    xyz = nodes.new("ShaderNodeSeparateXYZ")
    above = nodes.new("ShaderNodeMath")
    above.operation = "GREATER_THAN"
    above.inputs[1].default_value = 0.0
    ambient = nodes.new("ShaderNodeMixRGB")
    ambient.inputs["Color1"].default_value = (*frame["ambient_ground"], 1)
    ambient.inputs["Color2"].default_value = (*frame["ambient_sky"], 1)
    path = nodes.new("ShaderNodeLightPath")
    sky = nodes.new("ShaderNodeMixRGB")
    sky.inputs["Color2"].default_value = (*frame["background"], 1)
    links.new(coords.outputs["Generated"], xyz.inputs["Vector"])
    links.new(xyz.outputs["Z"], above.inputs[0])
    links.new(above.outputs["Value"], ambient.inputs["Fac"])
    links.new(ambient.outputs["Color"], sky.inputs["Color1"])
    links.new(path.outputs["Is Camera Ray"], sky.inputs["Fac"])
    links.new(sky.outputs["Color"], nodes["Background"].inputs["Color"])
    scene.world = world


def main():
    args = parse_args()
    with open(os.path.join(args.dir, "frame.json")) as f:
        frame = json.load(f)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    import_instances(args.dir, frame)
    set_camera(scene, frame)
    add_lights(scene, frame)
    set_world(scene, frame)
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False
    scene.cycles.use_adaptive_sampling = False
    scene.view_settings.view_transform = "Standard"  # plain sRGB, as berrysynth writes
    layer = scene.view_layers[0]
    layer.use_pass_z = True
    layer.use_pass_object_index = True

    seconds = []
    for _ in range(args.frames):
        start = time.perf_counter()
        bpy.ops.render.render()
        seconds.append(time.perf_counter() - start)
    if args.png:
        bpy.data.images["Render Result"].save_render(args.png)
    print(json.dumps({"blender_seconds_per_frame": statistics.median(seconds), "samples": scene.cycles.samples,
                      "width": scene.render.resolution_x, "height": scene.render.resolution_y,
                      "triangles": frame["triangles"], "seconds": seconds}), flush=True)


main()
