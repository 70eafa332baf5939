# A game server's own project that embeds rockd's generation core: find_package(rock) and link
# rock::core. Build it against an install of rockd's core:
#   cmake --install build --prefix /tmp/rock
#   cmake -S examples/embed -B /tmp/embed -DCMAKE_PREFIX_PATH=/tmp/rock && cmake --build /tmp/embed
cmake_minimum_required(VERSION 3.25)
project(embed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(rock 0.1 REQUIRED)
add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE rock::core)
