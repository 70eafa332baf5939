# rock_fuzz: the query parser (server/src/query.cpp), parameter parsing and small generations.
add_executable(rock_fuzz rock_fuzz.cpp ${PROJECT_SOURCE_DIR}/server/src/query.cpp)
target_include_directories(rock_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/include)
target_link_libraries(rock_fuzz PRIVATE rock_core)
target_link_options(rock_fuzz PRIVATE -fsanitize=fuzzer)

# http_head_fuzz: the strict HTTP/1.1 request head (server/src/http_head.cpp), any bytes.
add_executable(http_head_fuzz http_head_fuzz.cpp ${PROJECT_SOURCE_DIR}/server/src/http_head.cpp)
target_include_directories(http_head_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/include)
target_link_options(http_head_fuzz PRIVATE -fsanitize=fuzzer)
