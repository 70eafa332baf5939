// Shared by the fragment shaders (prepended at build time): one key light plus ambient, as the
// thesis's figures are lit, and the triangle-edge overlay of `wire` (figs. 19–22).
uniform vec3 light_direction;  // view space, towards the light
uniform bool wire;

float key_light(vec3 n) {
  return 0.28 + 0.72 * max(dot(normalize(n), light_direction), 0.0);
}

// 1 on a triangle's edges (about a pixel wide, from the barycentric derivatives), 0 inside.
float edge_factor(vec3 b) {
  vec3 d = fwidth(b);
  vec3 a = smoothstep(vec3(0.0), d * 1.2, b);
  return 1.0 - min(min(a.x, a.y), a.z);
}

vec3 with_wire(vec3 color, vec3 b) {
  return wire ? mix(color, vec3(0.35, 0.42, 0.95), edge_factor(b) * 0.85) : color;
}
