# A game that vendors ExtremeFace with add_subdirectory (or FetchContent, which does the same).
cmake_minimum_required(VERSION 3.25)
project(xf_subdirectory_consumer LANGUAGES CXX)
add_subdirectory(${XF_SOURCE_DIR} extreme_face)
add_executable(consumer ../consumer/main.cpp)
target_link_libraries(consumer PRIVATE xf::extreme_face)
# Not the top-level project: ExtremeFace must not add its tests, benchmarks, game or tools.
foreach(t xf_ecs_tests xf_bench_ecs extreme_face_game xf)
  if(TARGET ${t})
    message(FATAL_ERROR "add_subdirectory consumer: ExtremeFace defined '${t}' although it is not the top-level project")
  endif()
endforeach()
message(STATUS "subdirectory consumer: only ExtremeFace's libraries were added")
