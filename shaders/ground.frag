// The ground under the rock (preview `ground=true`): no plane of its own, only a soft contact
// shadow, darkest under the rock's footprint and fading out, so it sits on any background.
uniform vec2 footprint_centre;  // object space x, z
uniform vec2 footprint_radii;   // half the rock's x and z extents
in vec3 v_model_position;
out vec4 fragment;

void main() {
  vec2 d = (v_model_position.xz - footprint_centre) / footprint_radii;
  float r = length(d);
  float shadow = 0.55 * (1.0 - smoothstep(0.35, 1.35, r));
  fragment = vec4(0.0, 0.0, 0.0, shadow);
}
