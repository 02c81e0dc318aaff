# Fuzz targets for the input readers (docs/fuzzing.md): the scene reader (TOML plus
# --set), the lab importer, the mesh loader and the tracker's corrections file.
#
# Always: fuzz_replay_<target>, each target's LLVMFuzzerTestOneInput with a plain
# main() (tests/fuzz/replay_main.cpp) that feeds it every file of the corpus, and the
# ctest tests fuzz_replay.<target> (labels fast, fuzz). Any compiler; no libFuzzer.
#
# With -DMILLSIM_FUZZ=ON (clang only): fuzz_<target>, the libFuzzer executables.
# The libraries must be instrumented too, so configure with (scripts/fuzz.sh does):
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DMILLSIM_FUZZ=ON \
#     -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"

option(MILLSIM_FUZZ "Build the libFuzzer targets fuzz_<target> (clang; see docs/fuzzing.md)" OFF)

set(MILLSIM_FUZZ_DIR ${CMAKE_SOURCE_DIR}/tests/fuzz)
set(MILLSIM_FUZZ_TARGETS scene lab_csv mesh corrections)

if(MILLSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MILLSIM_FUZZ=ON needs clang (libFuzzer); configure as in cmake/fuzz.cmake")
  endif()
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(FATAL_ERROR "MILLSIM_FUZZ=ON: the libraries must be instrumented too; add "
                        "-DCMAKE_CXX_FLAGS=\"-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined\"")
  endif()
endif()

# The readers each target reaches, linked as millsim_tests links them.
function(millsim_fuzz_link exe name)
  if(name STREQUAL "scene" OR name STREQUAL "mesh")
    target_link_libraries(${exe} PRIVATE millsim_core ${HDF5_C_LIBRARIES} PkgConfig::TOMLPP PkgConfig::ASSIMP)
  else()
    target_link_libraries(${exe} PRIVATE millsim_analysis millsim_media millsim_core ${HDF5_C_LIBRARIES} PkgConfig::TOMLPP)
  endif()
  target_include_directories(${exe} PRIVATE ${MILLSIM_FUZZ_DIR})
endfunction()

foreach(name IN LISTS MILLSIM_FUZZ_TARGETS)
  add_executable(fuzz_replay_${name} ${MILLSIM_FUZZ_DIR}/fuzz_${name}.cpp ${MILLSIM_FUZZ_DIR}/replay_main.cpp)
  millsim_fuzz_link(fuzz_replay_${name} ${name})
  add_test(NAME fuzz_replay.${name} COMMAND fuzz_replay_${name} ${MILLSIM_FUZZ_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fast;fuzz" TIMEOUT 300)

  if(MILLSIM_FUZZ)
    add_executable(fuzz_${name} ${MILLSIM_FUZZ_DIR}/fuzz_${name}.cpp)
    millsim_fuzz_link(fuzz_${name} ${name})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
