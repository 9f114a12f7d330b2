# A separate project that uses an installed egopose the way an app developer would:
# find_package(egopose) and the C API, once through the shared library and once through the
# static archive. tests/consumer/run_consumer_test.sh builds and runs it against a device-style
# install (no tests, bench, converter or OpenCV).
cmake_minimum_required(VERSION 3.16)
project(egopose_consumer LANGUAGES C CXX)

find_package(egopose 0.1 REQUIRED)

add_executable(consumer_shared consumer.c)
target_link_libraries(consumer_shared PRIVATE egopose::egopose)

if(TARGET egopose::egopose_static)
  add_executable(consumer_static consumer.c)
  target_link_libraries(consumer_static PRIVATE egopose::egopose_static)
else()
  message(FATAL_ERROR "the installed egopose has no egopose::egopose_static")
endif()
