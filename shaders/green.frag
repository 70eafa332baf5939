// The thesis's modelling view: plain green, lit by the key light; with the default mix of 0.5
// it is the "half flat / half phong" look of most of its figures (3.4.2).
in vec3 v_normal;
in vec3 v_model_normal;
in vec3 v_model_position;
in vec3 v_barycentric;
in float v_occlusion;
out vec4 fragment;

void main() {
  vec3 green = vec3(0.25, 0.62, 0.22);
  fragment = vec4(with_wire(green * key_light(v_normal), v_barycentric), 1.0);
}
