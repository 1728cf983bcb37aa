# A project that consumes an installed gearc core with find_package(gearc).
cmake_minimum_required(VERSION 3.16)
project(gearc_consumer C)
find_package(gearc 0.1 REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE gearc::core)
