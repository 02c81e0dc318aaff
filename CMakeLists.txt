cmake_minimum_required(VERSION 3.25)
project(millsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off keeps results bit-identical whatever the compiler fuses. -O3 gives the
# same bytes as -O2 (no reassociation without -ffast-math) and 6 to 25 % more particle-steps
# per second (docs/performance.md, -O3).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -ffp-contract=off)
include(cmake/sanitizers.cmake)
include(cmake/pch.cmake)

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB_RECURSE MILLSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(millsim_core OBJECT ${MILLSIM_SOURCES})
millsim_pch(millsim_core)
# The fused contact kernels and the balls' lanes vectorise only without errno (for the square roots) and without
# trapping math (for the selects between values computed on every lane). Neither changes
# a value IEEE arithmetic gives: they let the compiler ignore the floating-point flags, which
# millsim never reads (contact/fused_law.hpp; tests/test_fused_law.cpp checks the bits).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/contact/fused_linear_history.cpp
                            ${CMAKE_SOURCE_DIR}/src/dynamics/ball_lanes.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math" SKIP_PRECOMPILE_HEADERS ON)
target_include_directories(millsim_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(millsim_core PUBLIC MILLSIM_VERSION="${PROJECT_VERSION}"
                           MILLSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(millsim_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE PkgConfig::ASSIMP PkgConfig::TOMLPP)
# Bullet is public only for its defines (BT_USE_DOUBLE_PRECISION must agree everywhere).
target_link_libraries(millsim_core PUBLIC PkgConfig::BULLET)
target_include_directories(millsim_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(millsim_core PRIVATE ${HDF5_C_LIBRARIES})

# Images, PNG files (libpng) and FFmpeg video I/O, shared by the renderer and the tracker.
# libpng and FFmpeg are public: every target that links these objects needs the libraries
# (and tests/test_tracker.cpp calls libpng itself).
file(GLOB MILLSIM_MEDIA_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/media/*.cpp)
add_library(millsim_media OBJECT ${MILLSIM_MEDIA_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_media)
target_include_directories(millsim_media PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(millsim_media PUBLIC millsim_core PkgConfig::PNG PkgConfig::FFMPEG)

# Analysis (measurands, statistics, comparison) reads runs and lab data; the core never includes it.
file(GLOB_RECURSE MILLSIM_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/analysis/*.cpp)
add_library(millsim_analysis OBJECT ${MILLSIM_ANALYSIS_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_analysis)
target_include_directories(millsim_analysis PUBLIC ${CMAKE_SOURCE_DIR}/analysis)
# The tracker's frames are media images (media/frame_source.hpp).
target_link_libraries(millsim_analysis PUBLIC millsim_core millsim_media nlohmann_json::nlohmann_json PkgConfig::FFTW PRIVATE PkgConfig::TOMLPP)

# Off-screen renderer of runs (OSMesa, docs/rendering.md).
file(GLOB MILLSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.cpp)
add_library(millsim_render OBJECT ${MILLSIM_RENDER_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_render)
target_include_directories(millsim_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(millsim_render PUBLIC millsim_analysis millsim_media PkgConfig::OSMESA PRIVATE PkgConfig::TOMLPP)

# Sweeps and calibration (docs/sweep-format.md): an SQLite catalogue, local worker processes or
# MPI ranks, surrogate search with NLopt. Reads measure JSON through the analysis library.
find_package(SQLite3 REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
file(GLOB MILLSIM_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sweep/*.cpp)
add_library(millsim_sweep OBJECT ${MILLSIM_SWEEP_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_sweep)
target_include_directories(millsim_sweep PUBLIC ${CMAKE_SOURCE_DIR})
# The C API only: mpi.h would otherwise pull in the deprecated C++ bindings.
target_compile_definitions(millsim_sweep PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_link_libraries(millsim_sweep PUBLIC millsim_analysis SQLite::SQLite3 MPI::MPI_C PkgConfig::NLOPT PRIVATE PkgConfig::TOMLPP)

# The sim-to-real gap diagnosis (docs/diagnosis.md): effects, their response library
# through the sweep engine, the fit and the report.
file(GLOB MILLSIM_DIAGNOSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/diagnose/*.cpp)
add_library(millsim_diagnose OBJECT ${MILLSIM_DIAGNOSE_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_diagnose)
target_compile_definitions(millsim_diagnose PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_link_libraries(millsim_diagnose PUBLIC millsim_sweep PRIVATE PkgConfig::TOMLPP)

# Configuration comparisons (docs/2d-vs-3d.md): one speed sweep per configuration through
# the sweep engine, then the curves, transition speeds and figures.
file(GLOB MILLSIM_CONFIGS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/*.cpp)
add_library(millsim_configs OBJECT ${MILLSIM_CONFIGS_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
millsim_pch(millsim_configs)
target_compile_definitions(millsim_configs PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_link_libraries(millsim_configs PUBLIC millsim_sweep PRIVATE PkgConfig::TOMLPP)

file(GLOB MILLSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cpp)
add_executable(millsim ${MILLSIM_APP_SOURCES})
millsim_pch(millsim)
target_link_libraries(millsim PRIVATE millsim_configs millsim_diagnose millsim_sweep millsim_render millsim_analysis millsim_media millsim_core PkgConfig::TOMLPP)

enable_testing()
find_package(GTest REQUIRED)
file(GLOB MILLSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(millsim_tests ${MILLSIM_TEST_SOURCES})
millsim_pch(millsim_tests <gtest/gtest.h>)
target_include_directories(millsim_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(millsim_tests PRIVATE millsim_configs millsim_diagnose millsim_sweep millsim_render millsim_analysis millsim_media millsim_core GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES} PkgConfig::TOMLPP)
target_compile_definitions(millsim_tests PRIVATE MILLSIM_BINARY="$<TARGET_FILE:millsim>")
add_dependencies(millsim_tests millsim)
include(GoogleTest)
gtest_discover_tests(millsim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)
include(cmake/fuzz.cmake)
