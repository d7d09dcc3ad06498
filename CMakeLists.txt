cmake_minimum_required(VERSION 3.25)
project(annevo VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # static libraries are linked into libann.so
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ANNEVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANNEVO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ANNEVO_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ANNEVO_BUILD_SIM "Build the swarmsim host and the libann.so plugin (needs ODE, OSG, TinyXML2)" ON)
option(ANNEVO_FUZZ "Build the libFuzzer targets (clang only; docs/fuzzing.md): every library instrumented" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# Assertions (programmer mistakes, STYLE.md 6) stay on in every build type.
string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

if(ANNEVO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz build (scripts/fuzz.sh): the libraries under test are compiled with
# coverage instrumentation for libFuzzer plus AddressSanitizer and UBSan (any
# undefined behaviour aborts); only the fuzz targets link libFuzzer itself.
if(ANNEVO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ANNEVO_FUZZ needs clang: CC=clang CXX=clang++ cmake -DANNEVO_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc libcgraph)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # CMA-ES (src/evo/cmaes.cpp)

# Scenario and robot files (swarmsim and annevo-robot).
find_package(tinyxml2 CONFIG QUIET)
if(NOT TARGET tinyxml2::tinyxml2)
  pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
  add_library(tinyxml2::tinyxml2 ALIAS PkgConfig::TINYXML2)
endif()
# ROS 1 (Debian's roscpp and message packages): annevo-robot and swarmsim --ros.
pkg_check_modules(ROS IMPORTED_TARGET roscpp)
if(ROS_FOUND AND EXISTS /usr/include/sensor_msgs/Range.h AND EXISTS /usr/include/geometry_msgs/Twist.h
   AND EXISTS /usr/include/rosgraph_msgs/Clock.h)
  set(ANNEVO_HAVE_ROS ON)
else()
  set(ANNEVO_HAVE_ROS OFF)
  message(STATUS "ROS 1 not found (libroscpp-dev, libsensor-msgs-dev, libgeometry-msgs-dev, libros-rosgraph-msgs-dev): no annevo-robot, no swarmsim --ros")
endif()

# MPI (Open MPI, libopenmpi-dev): annevo benchmark/experiment spread their runs
# over the ranks when mpirun starts them (docs/cluster.md). Optional.
option(ANNEVO_WITH_MPI "Use MPI where found" ON)
set(ANNEVO_HAVE_MPI OFF)
if(ANNEVO_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(ANNEVO_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found (libopenmpi-dev): annevo runs in one process only")
  endif()
endif()

if(ANNEVO_BUILD_SIM)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
  find_package(OpenSceneGraph REQUIRED COMPONENTS osg osgDB osgViewer osgGA osgUtil osgText)
endif()

# Libraries, lowest layer first (DESIGN.md: ann <- evo <- controllers <- components).
add_subdirectory(src/annevo)
add_subdirectory(src/ann)
add_subdirectory(src/evo)
add_subdirectory(src/tasks)
add_subdirectory(src/distributed)
add_subdirectory(src/cli)
add_subdirectory(src/run)
add_subdirectory(src/controllers)
add_subdirectory(src/robot)
if(ANNEVO_BUILD_SIM)
  add_subdirectory(src/sim)
  add_subdirectory(src/components)
endif()
add_subdirectory(src/report)
add_subdirectory(src/tools)

if(ANNEVO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ANNEVO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ANNEVO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
