// Shared by the fragment shaders (prepended at build time): the lights, the bump mapping, the
// triangle-edge overlay of `wire` (figs. 19–22) and the output transform.
uniform vec3 light_direction;  // view space, towards the key light
uniform vec3 up_direction;     // view space, the world's up: sky above, ground below
uniform bool wire;

// The thesis's figures: one key light plus a flat ambient (the green and normals views).
float key_light(vec3 n) {
  return 0.28 + 0.72 * max(dot(normalize(n), light_direction), 0.0);
}

// A rock outdoors: a warm key light, a sky/ground hemisphere for the ambient, darkened by the
// mesh's own ambient occlusion; specular only where `specular` > 0 (gems, mica glints), with a
// Blinn–Phong lobe as narrow as `roughness` says. Linear light in, linear light out.
vec3 outdoor_light(vec3 albedo, vec3 n, float ao, float roughness, float specular) {
  float ndl = max(dot(n, light_direction), 0.0);
  float sky = dot(n, up_direction) * 0.5 + 0.5;
  vec3 ambient = mix(vec3(0.10, 0.09, 0.08), vec3(0.30, 0.34, 0.40), sky) * ao;
  vec3 color = albedo * (ambient + vec3(1.30, 1.23, 1.12) * ndl);
  if (specular > 0.0) {
    vec3 h = normalize(light_direction + vec3(0.0, 0.0, 1.0));
    float shininess = 2.0 / max(roughness * roughness * roughness * roughness, 1e-4);
    color += specular * vec3(1.6) * pow(max(dot(n, h), 0.0), min(shininess, 4096.0)) * ndl;
  }
  return color;
}

// Linear light to the display: a gentle shoulder so highlights do not clip, then sRGB's gamma.
vec3 to_display(vec3 c) {
  c = c / (1.0 + 0.12 * c);
  return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2));
}

// Bump mapping (thesis 5.1.2): the normal tilted against the height's gradient. `gradient` is the
// slope of the height in object space (metres per metre); only its part along the surface tilts.
vec3 bumped(vec3 model_normal, vec3 gradient, mat3 to_view) {
  vec3 n = normalize(model_normal);
  vec3 surface = gradient - dot(gradient, n) * n;
  return normalize(to_view * (n - surface));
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
