// The preview's fragments: the material of materials.glsl, lit outdoors (lighting.glsl).
uniform mat3 normal_to_view;

in vec3 v_normal;
in vec3 v_model_normal;
in vec3 v_model_position;
in vec3 v_barycentric;
in float v_occlusion;
out vec4 fragment;

void main() {
  vec3 coord = v_model_position * grain;
  Surface s = surface_at(coord);
  vec3 normal = bumped(v_model_normal, bump_gradient(coord, v_model_position, s), normal_to_view);
  vec3 color = outdoor_light(s.albedo, normal, v_occlusion, roughness, s.specular);
  fragment = vec4(with_wire(to_display(color), v_barycentric), 1.0);
}
