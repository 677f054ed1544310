# The 1D Brusselator Hopf example, built against an installed aerohopf:
#   cmake -S examples/brusselator -B build-ex -DCMAKE_PREFIX_PATH=<aerohopf prefix> && cmake --build build-ex
cmake_minimum_required(VERSION 3.20)
project(aerohopf_brusselator CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(aerohopf REQUIRED)
add_executable(brusselator main.cpp)
target_link_libraries(brusselator PRIVATE aerohopf::aerohopf)
