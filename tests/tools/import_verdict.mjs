// Whether an importer read a rockd file right, from one JSON line of tests/tools/importers.mjs
// (or the Blender and Godot 3 scripts beside it): [verdict, why], the verdict one of "right",
// "refused" (the client failed loudly) and "WRONG". Right: one level of the rock drawn, never the
// collider, with its material (and its three maps when textured), at its size, and a collision
// shape where the client has a way to make one (Godot). The file's name says what it holds.
export function verdict(r) {
  if (!r) return ['—', ''];
  if (!r.loaded) return ['refused', r.error || ''];
  const name = r.file.replace(/\.glb$/, '');
  const problems = [];
  if (r.drawn.length !== 1) problems.push(`${r.drawn.length} meshes drawn`);
  if (r.drawn.some((d) => d.triangles === 0)) problems.push('empty mesh');
  if (r.collider === 'drawn') problems.push('collider drawn');
  if (r.materials < 1) problems.push('no material');
  if (/textures|everything|godot3-hull/.test(name) && r.images < 3) problems.push(`${r.images} images`);
  if (r.diagonal_m !== undefined && (r.diagonal_m > 3 || r.diagonal_m < 0.5)) problems.push(`${Math.round(r.diagonal_m)} m across`);
  const wantsShape = /collider|everything|godot3/.test(name);
  if (r.client === 'godot3' && wantsShape && !(r.shapes || []).length) problems.push('no collision shape');
  return [problems.length ? 'WRONG' : 'right', problems.join(', ')];
}

