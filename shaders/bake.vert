#version 330 core
// Texture baking: each triangle drawn where its UVs put it in the texture, carrying what the
// material needs at the surface point (object space) and the frame of its tangent space.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;  // glTF TANGENT: xyz, and w the bitangent's sign
layout(location = 3) in vec2 uv;
layout(location = 4) in float occlusion;

out vec3 v_model_position;
out vec3 v_normal;
out vec3 v_tangent;
out vec3 v_bitangent;
out float v_occlusion;

void main() {
  v_model_position = position;
  v_normal = normal;
  v_tangent = tangent.xyz;
  // As a glTF viewer builds it (three.js: normalize(cross(normal, tangent) · w) per vertex).
  v_bitangent = normalize(cross(normal, tangent.xyz) * tangent.w);
  v_occlusion = occlusion;
  // glTF's v runs down the image, GL's rows up the framebuffer: row 0, read back first, is v = 0,
  // the image's first row.
  gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
