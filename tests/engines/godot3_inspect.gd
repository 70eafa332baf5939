# Loads glTF files Godot 3's editor has imported and prints one JSON line per file, as
# tests/tools/importers.mjs does for the other clients.
#   godot3 --no-window --path PROJECT -s godot3_inspect.gd a.glb b.glb ...   (res:// paths)
extends SceneTree

var drawn = []
var materials = {}
var images = {}
var shapes = []
var collider_drawn = false
var size = 0.0
var albedo = ""

func visit(node, transform):
	var t = transform
	if node is Spatial:
		t = transform * node.transform
	if node is MeshInstance and node.visible and node.mesh:
		var faces = node.mesh.get_faces().size() / 3
		drawn.append({"name": node.name, "triangles": faces})
		if "convcolonly" in node.name or "collider" in node.name:
			collider_drawn = true
		var box = t.xform(node.mesh.get_aabb().size)
		size = max(size, node.mesh.get_aabb().size.length() * t.basis.get_scale().x)
		for s in range(node.mesh.get_surface_count()):
			var m = node.get_surface_material(s)
			if m == null:
				m = node.mesh.surface_get_material(s)
			if m:
				materials[m.resource_name + str(m.get_instance_id())] = true
				if m is SpatialMaterial:
					if m.albedo_texture and albedo == "":
						albedo = m.resource_path + " " + m.albedo_texture.resource_path
					for tex in [m.albedo_texture, m.normal_texture, m.ao_texture, m.roughness_texture]:
						if tex:
							images[tex.get_rid().get_id()] = true
	if node is CollisionShape and node.shape:
		var s = node.shape
		var row = {"shape": s.get_class()}
		if s is ConvexPolygonShape:
			row["points"] = s.points.size()
		if s is BoxShape:
			row["extents"] = [s.extents.x, s.extents.y, s.extents.z]
		row["body"] = node.get_parent().get_class()
		shapes.append(row)
	for c in node.get_children():
		visit(c, t)

func _init():
	for path in OS.get_cmdline_args():
		if not path.ends_with(".glb"):
			continue
		drawn = []
		materials = {}
		images = {}
		shapes = []
		collider_drawn = false
		size = 0.0
		albedo = ""
		var scene = load("res://" + path.get_file())
		var row = {"file": path.get_file(), "client": "godot3"}
		if scene == null:
			row["loaded"] = false
			row["error"] = "Godot 3 could not import it"
		else:
			var root = scene.instance()
			visit(root, Transform())
			var lods = {}
			for d in drawn:
				var i = d["name"].find("_LOD")
				if i >= 0:
					lods[d["name"].substr(i, 5)] = true
			row["loaded"] = true
			row["drawn"] = drawn
			row["materials"] = materials.size()
			row["images"] = images.size()
			row["lod_levels"] = max(1, lods.size())
			row["collider"] = "drawn" if collider_drawn else ("hidden" if shapes.size() > 0 else "absent")
			row["shapes"] = shapes
			row["diagonal_m"] = size
			row["albedo"] = albedo
			root.free()
		print(to_json(row))
	quit()
