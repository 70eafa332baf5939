// The granite shader (thesis 3.4.3, after the granite example of "OpenGL Shading Language",
// ch. 15): a 3D texture holds four octaves of the project's gradient noise in R, G, B and A;
// the high-frequency fourth octave makes the grain — dark mica specks and light feldspar in a
// grey quartz body — and the low octaves a faint mottling. `grain` scales the texture.
uniform sampler3D noise_volume;
uniform float grain;

in vec3 v_normal;
in vec3 v_model_position;
in vec3 v_barycentric;
out vec4 fragment;

void main() {
  vec4 n = texture(noise_volume, v_model_position * grain);
  float fine = n.a;                                    // octave 4, 0.5 = zero
  float mottle = (n.r - 0.5) * 0.35 + (n.g - 0.5) * 0.2 + (n.b - 0.5) * 0.3;
  vec3 body = vec3(0.60, 0.59, 0.57) * (1.0 + mottle);
  float dark = smoothstep(0.57, 0.63, fine);           // mica
  float light = smoothstep(0.43, 0.37, fine);          // feldspar
  vec3 stone = mix(mix(body, vec3(0.13, 0.12, 0.12), dark), vec3(0.86, 0.84, 0.80), light);
  fragment = vec4(with_wire(stone * key_light(v_normal), v_barycentric), 1.0);
}
