// Texture baking: the preview's material (materials.glsl) at the surface point, written as glTF
// PBR maps. Base colour in sRGB; the bumped normal in the tangent space a viewer rebuilds from
// TANGENT and NORMAL (the inverse of its TBN matrix, so it decodes to the same direction even
// where the interpolated frame is not orthogonal); occlusion, roughness and metallic in R, G, B.
// With `has_detail` the surface is a finer rock's (rock/normal_transfer.hpp: its object-space
// normal at this texel, and its ambient occlusion there), seen through this mesh's frame: a
// high-to-low bake.
uniform sampler2D detail_normals;
uniform bool has_detail;

in vec3 v_model_position;
in vec3 v_normal;
in vec3 v_tangent;
in vec3 v_bitangent;
in float v_occlusion;

layout(location = 0) out vec4 base_color_out;
layout(location = 1) out vec4 normal_out;
layout(location = 2) out vec4 orm_out;

vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec3 coord = v_model_position * grain;
  Surface s = surface_at(coord);
  vec3 n = normalize(v_normal);
  vec3 surface = n;
  float occlusion = v_occlusion;
  if (has_detail) {
    vec4 d = texelFetch(detail_normals, ivec2(gl_FragCoord.xy), 0);
    if (d.w > 0.25) {  // w ≤ 0 where the transfer found none (never expected), else ½ + ½ occlusion
      surface = normalize(d.xyz);
      occlusion = d.w * 2.0 - 1.0;
    }
  }
  vec3 g = bump_gradient(coord, v_model_position, s);
  vec3 bumped_normal = normalize(surface - (g - dot(g, surface) * surface));
  mat3 tbn = mat3(normalize(v_tangent), normalize(v_bitangent), n);
  vec3 t = normalize(inverse(tbn) * bumped_normal);
  base_color_out = vec4(linear_to_srgb(s.albedo), 1.0);
  normal_out = vec4(t * 0.5 + 0.5, 1.0);
  // Glints (mica, a gem's facets) are where the preview adds specular: smoother there.
  orm_out = vec4(occlusion, roughness * (1.0 - 0.5 * s.specular), 0.0, 1.0);
}
