include(${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
embed_file(${CMAKE_CURRENT_BINARY_DIR}/openapi_yaml.cpp ${PROJECT_SOURCE_DIR}/api/openapi.yaml rockd::embedded::openapi_yaml)
embed_file(${CMAKE_CURRENT_BINARY_DIR}/gallery_html.cpp ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html rockd::embedded::gallery_html)

# rockd_service: the routes and everything around them, as a library so tests run it in-process.
add_library(rockd_service STATIC
  src/query.cpp
  src/negotiation.cpp
  src/metrics.cpp
  src/problem.cpp
  src/gzip.cpp
  src/logging.cpp
  src/schema_json.cpp
  src/service.cpp
  src/http_head.cpp
  src/vendor_files.cpp
  src/gated_server.cpp
  src/memory_budget.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_yaml.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/gallery_html.cpp
)
target_include_directories(rockd_service PUBLIC include)
target_link_libraries(rockd_service PUBLIC rock_core rock_render PkgConfig::HTTPLIB spdlog::spdlog nlohmann_json::nlohmann_json PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)

add_executable(rockd src/main.cpp)
target_link_libraries(rockd PRIVATE rockd_service CLI11::CLI11)
