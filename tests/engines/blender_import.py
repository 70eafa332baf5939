# Imports glTF files into Blender (3.4 from Debian) one at a time and prints one JSON line per
# file, as tests/tools/importers.mjs does for the other clients.
#   blender -b --factory-startup --python tests/engines/blender_import.py -- a.glb b.glb ...
import json
import re
import sys

import numpy

# Debian's Blender 3.4 importer still uses numpy.bool, which NumPy 1.24 removed: without this no
# glTF imports at all (a Blender bug, not the file's).
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402

files = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
for path in files:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    row = {"file": path, "client": "blender"}
    try:
        result = bpy.ops.import_scene.gltf(filepath=path)
        if "FINISHED" not in result:
            raise RuntimeError(str(result))
    except Exception as e:  # the importer's own message, e.g. an unsupported required extension
        row.update(loaded=False, error=str(e).strip().splitlines()[-1][:200])
        print(json.dumps(row), flush=True)
        continue
    drawn, collider, body = [], "absent", False
    for o in bpy.context.scene.objects:
        if o.get("rockd") is not None or "physics" in str(o.get("rockd", "")):
            body = True
        if re.search(r"-convcolonly$", o.name):
            collider = "drawn" if o.type == "MESH" and o.visible_get() else "hidden"
        if o.type == "MESH" and o.visible_get():
            triangles = sum(len(p.vertices) - 2 for p in o.data.polygons)
            drawn.append({"name": o.name, "triangles": triangles})
    lods = {m.group(0) for d in drawn for m in [re.search(r"_LOD\d", d["name"])] if m}
    row.update(loaded=True, drawn=drawn, materials=len([m for m in bpy.data.materials if m.users]),
               images=len([i for i in bpy.data.images if i.users]), lod_levels=max(1, len(lods)),
               collider=collider, body=body)
    print(json.dumps(row), flush=True)
