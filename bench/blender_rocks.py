# Blender's own Rock Generator (the "add_mesh_rocks" operator of Blender's bundled
# add_mesh_extra_objects add-on), timed inside Blender: run by bench/blender.sh as
#   blender -b --factory-startup --python bench/blender_rocks.py -- DETAIL SEEDS
# For each seed it starts from an empty scene, adds one rock with the given detail (its
# subdivision level, in the viewport and for rendering alike) and evaluates the modifier stack
# to the final mesh, the mesh a user would export; one line per rock:
#   BLENDER detail=D seed=S triangles=N seconds=T
# Blender's start-up and the scene reset are outside the timed part, so the figure is generous
# to Blender.
import sys
import time

import addon_utils
import bpy

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
detail = int(args[0]) if args else 3
seeds = int(args[1]) if len(args) > 1 else 3

for seed in range(1, seeds + 1):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("add_mesh_extra_objects", default_set=True)
    start = time.perf_counter()
    bpy.ops.mesh.add_mesh_rock(use_random_seed=False, user_seed=seed, detail=detail, display_detail=detail)
    rock = bpy.context.active_object
    mesh = rock.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
    mesh.calc_loop_triangles()
    triangles = len(mesh.loop_triangles)
    seconds = time.perf_counter() - start
    print(f"BLENDER detail={detail} seed={seed} triangles={triangles} seconds={seconds:.6f}", flush=True)
