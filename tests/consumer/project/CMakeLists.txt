# A tiny external project using the installed carepath package.
cmake_minimum_required(VERSION 3.25)
project(carepath_consumer LANGUAGES CXX)
find_package(carepath 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE carepath::planner)
