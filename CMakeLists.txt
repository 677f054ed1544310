cmake_minimum_required(VERSION 3.20)
project(aerohopf VERSION 0.1.0 LANGUAGES C CXX)

# Direct flutter-boundary analysis: Euler CFD + modal structure, Hopf points by KINSOL.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROHOPF_BUILD_TESTS "Build the test suite" ON)
option(AEROHOPF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AEROHOPF_WERROR "Treat warnings as errors in aerohopf's own targets" OFF)
option(AEROHOPF_FUZZ "Build the libFuzzer targets in fuzz/ (clang; libraries get ASan, UBSan and coverage)" OFF)
if(AEROHOPF_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AEROHOPF_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++ (scripts/fuzz does)")
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AerohopfModule)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src)
add_subdirectory(bench)

if(AEROHOPF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(AEROHOPF_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- installation and CMake package config: find_package(aerohopf) ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/aerohopf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT aerohopfTargets NAMESPACE aerohopf::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerohopf)
configure_package_config_file(cmake/aerohopfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aerohopfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerohopf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aerohopfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aerohopfConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/aerohopfConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerohopf)
