# rock_render: the headless EGL preview renderer. The core stays free of GL; this library is
# the only place that includes an OpenGL header.
include(${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(embedded_sources)
foreach(shader rock.vert lighting.glsl materials.glsl material.frag green.frag normals.frag ground.frag bake.vert bake.frag
    textured.vert textured.frag)
  string(REPLACE "." "_" symbol ${shader})
  embed_file(${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp ${shader_dir}/${shader} rock::render::embedded::${symbol})
  list(APPEND embedded_sources ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp)
endforeach()

add_library(rock_render STATIC
  src/preview_params.cpp
  src/gl_context.cpp
  src/mesh_renderer.cpp
  src/png.cpp
  src/texture_bake.cpp
  src/render_pool.cpp
  ${embedded_sources}
)
target_include_directories(rock_render PUBLIC include PRIVATE src)
target_link_libraries(rock_render PUBLIC rock_core Threads::Threads PRIVATE OpenGL::OpenGL OpenGL::EGL PkgConfig::SPNG glm::glm)
