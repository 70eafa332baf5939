// Debugging view: the view-space normal as a colour (x → red, y → green, z → blue).
in vec3 v_normal;
in vec3 v_model_normal;
in vec3 v_model_position;
in vec3 v_barycentric;
in float v_occlusion;
out vec4 fragment;

void main() {
  fragment = vec4(with_wire(normalize(v_normal) * 0.5 + 0.5, v_barycentric), 1.0);
}
