// The preview of a textured rock: the file's own baked maps (texture_bake.hpp) instead of the
// procedural material, decoded as a glTF viewer decodes them, lit as every preview is
// (lighting.glsl). So the preview shows what the file shows: the finer rock's relief in the
// normal map, the occlusion in ORM's red.
uniform mat3 normal_to_view;
uniform sampler2D base_color_map;  // an sRGB texture: it samples as linear
uniform sampler2D normal_map;      // tangent space, the bake's frame
uniform sampler2D orm_map;         // occlusion, roughness, metallic
uniform float roughness;           // the material's, which the bake lowers by half where it glints

in vec3 v_normal;
in vec3 v_tangent;
in vec3 v_bitangent;
in vec2 v_uv;
in vec3 v_barycentric;
out vec4 fragment;

void main() {
  // The bake stored inverse(tbn) · n, so tbn · texel is the surface's normal again.
  mat3 tbn = mat3(normalize(v_tangent), normalize(v_bitangent), normalize(v_normal));
  vec3 mapped = normalize(tbn * (texture(normal_map, v_uv).xyz * 2.0 - 1.0));
  vec3 orm = texture(orm_map, v_uv).rgb;
  // The bake's roughness · (1 − specular / 2), undone; 8-bit steps below 2 % are no glint.
  float specular = clamp(2.0 * (1.0 - orm.g / roughness), 0.0, 1.0);
  specular = specular < 0.02 ? 0.0 : specular;
  vec3 color = outdoor_light(texture(base_color_map, v_uv).rgb, normalize(normal_to_view * mapped), orm.r, roughness,
                             specular);
  fragment = vec4(with_wire(to_display(color), v_barycentric), 1.0);
}
