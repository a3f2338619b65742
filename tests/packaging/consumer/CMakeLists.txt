# A project outside simcar's tree: what a user writes to use the installed package.
cmake_minimum_required(VERSION 3.16)
project(simcar_consumer LANGUAGES CXX)
find_package(simcar 0.1 CONFIG REQUIRED)
add_executable(simcar_consumer main.cpp)
target_link_libraries(simcar_consumer PRIVATE simcar::simcar)
