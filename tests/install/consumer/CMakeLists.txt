# A tiny solver-side project built against an installed Lamina.
cmake_minimum_required(VERSION 3.20)
project(LaminaConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Lamina 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Lamina::lamina)
