# Opens seqsim's exports in Blender, as an animator would, and compares what Blender shows with
# seqsim's own OBJ frames of the same animation.
#
#   blender -b --factory-startup --python blender_check.py -- BASE.obj CACHE.pc2 CACHE.mdd ANIM.glb OBJ_DIR FPS
#
# - BASE.obj imported with Blender's OBJ importer (axes as in the file: forward +Y, up +Z), with
#   a Mesh Cache modifier reading CACHE.pc2, then CACHE.mdd;
# - ANIM.glb imported with Blender's glTF importer (glTF +Y up becomes Blender's +Z up);
# - at frames 0, the middle one and the last, every vertex of the evaluated mesh must lie within
#   1e-5 of the frames' height of OBJ_DIR/frame_NNNN.obj. Exit status 0 when all agree, 1 otherwise.
import os
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
base_obj, pc2, mdd, glb, obj_dir, fps = args[0], args[1], args[2], args[3], args[4], float(args[5])


def read_obj_vertices(path):
    with open(path) as f:
        return [tuple(float(x) for x in line.split()[1:4]) for line in f if line.startswith("v ")]


frame_files = sorted(p for p in os.listdir(obj_dir) if p.endswith(".obj"))
frames = len(frame_files)
expected = {k: read_obj_vertices(os.path.join(obj_dir, frame_files[k])) for k in sorted({0, frames // 2, frames - 1})}
first = expected[0]
height = max(v[1] for v in first) - min(v[1] for v in first)  # the frames are +Y up
tolerance = 1e-5 * height
failures = []


def reset_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    return scene


def compare(label, frame, got, want):
    if len(got) != len(want):
        failures.append(f"{label} frame {frame}: {len(got)} vertices, expected {len(want)}")
        return
    worst = max(max(abs(a - b) for a, b in zip(g, w)) for g, w in zip(got, want))
    status = "ok" if worst <= tolerance else "FAILED"
    print(f"blender_check: {label} frame {frame}: largest difference {worst:.3g} (tolerance {tolerance:.3g}) {status}")
    if worst > tolerance:
        failures.append(f"{label} frame {frame}: largest difference {worst:.3g} > {tolerance:.3g}")


def evaluated_world_vertices(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    world = evaluated.matrix_world
    out = [tuple(world @ v.co) for v in mesh.vertices]
    evaluated.to_mesh_clear()
    return out


for cache, cache_format in ((pc2, "PC2"), (mdd, "MDD")):
    scene = reset_scene()
    bpy.ops.wm.obj_import(filepath=base_obj, forward_axis="Y", up_axis="Z")
    obj = bpy.context.selected_objects[0]
    modifier = obj.modifiers.new("seqsim", "MESH_CACHE")
    modifier.cache_format = cache_format
    modifier.filepath = cache
    modifier.frame_start = 0.0
    if cache_format == "MDD":
        modifier.time_mode = "TIME"  # MDD stores seconds: read them at the scene's frame rate
    for frame, want in expected.items():
        scene.frame_set(frame)
        compare(f"{cache_format} (Mesh Cache modifier)", frame, evaluated_world_vertices(obj), want)

scene = reset_scene()
# Debian 12's Blender 3.4.1 glTF importer fails on any file with its default shading
# ("NORMALS") under Debian's numpy 1.24 (np.bool was removed); the other shading modes work.
bpy.ops.import_scene.gltf(filepath=glb, import_shading="SMOOTH")
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
if len(meshes) != 1:
    failures.append(f"glTF: {len(meshes)} mesh objects imported, expected 1")
else:
    obj = meshes[0]
    keys = obj.data.shape_keys
    action = keys.animation_data.action if keys and keys.animation_data else None
    start = int(round(action.frame_range[0])) if action else 0  # where the importer put time 0
    print(f"blender_check: glTF: {len(keys.key_blocks) if keys else 0} shape keys, animation from frame {start}")
    for frame, want in expected.items():
        scene.frame_set(start + frame)
        # glTF (x, y, z), +Y up, is Blender's (x, -z, y).
        converted = [(x, -z, y) for x, y, z in want]
        compare("glTF (import_scene.gltf)", frame, evaluated_world_vertices(obj), converted)

if failures:
    print("blender_check: FAILED\n  " + "\n  ".join(failures))
    sys.exit(1)
print("blender_check: all frames agree")
