#version 330 core
// Every preview shader's vertex stage. Each triangle has its own three vertices carrying both
// the face normal and the vertex normal; the normal used for lighting is their linear mix
// (thesis 3.4.2: 0 is flat shading, 1 is phong), interpolated by the rasterizer per fragment.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 face_normal;
layout(location = 2) in vec3 vertex_normal;
layout(location = 3) in vec3 barycentric;
layout(location = 4) in float occlusion;

uniform mat4 model_view_projection;
uniform mat3 normal_to_view;
uniform float flat_to_phong;  // `mix`

out vec3 v_normal;          // view space
out vec3 v_model_normal;    // object space, for the bump gradient
out vec3 v_model_position;  // object space, metres: the 3D texture coordinate (times `grain`)
out vec3 v_barycentric;
out float v_occlusion;

void main() {
  v_model_normal = mix(face_normal, vertex_normal, flat_to_phong);
  v_normal = normal_to_view * v_model_normal;
  v_model_position = position;
  v_barycentric = barycentric;
  v_occlusion = occlusion;
  gl_Position = model_view_projection * vec4(position, 1.0);
}
