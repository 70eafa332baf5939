#version 330 core
// The preview of a textured rock: its file's vertex buffer as an engine draws it (NORMAL,
// TANGENT, TEXCOORD_0), each triangle with its own three vertices for the `wire` overlay.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;  // glTF TANGENT: xyz, and w the bitangent's sign
layout(location = 3) in vec2 uv;
layout(location = 4) in vec3 barycentric;

uniform mat4 model_view_projection;

out vec3 v_normal;  // object space, as the bake's frame
out vec3 v_tangent;
out vec3 v_bitangent;
out vec2 v_uv;
out vec3 v_barycentric;

void main() {
  v_normal = normal;
  v_tangent = tangent.xyz;
  v_bitangent = normalize(cross(normal, tangent.xyz) * tangent.w);  // as bake.vert builds it
  v_uv = uv;
  v_barycentric = barycentric;
  gl_Position = model_view_projection * vec4(position, 1.0);
}
