# Precompiled headers (-DMILLSIM_PCH=OFF to build without): every translation unit
# parses the standard library, Eigen (core/types.hpp) and nlohmann/json, and each test
# GoogleTest, which costs more than the file itself. CI builds everything twice (release and
# sanitizers, .ci/run), so what one parse saves counts twice. Each target gets its own
# header, built with its own flags: the libraries differ in definitions (MPI's C-only switch).
option(MILLSIM_PCH "Precompile the common headers" ON)

set(MILLSIM_PCH_HEADERS
    <algorithm> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <map> <memory> <optional>
    <sstream> <string> <vector>
    <nlohmann/json.hpp>
    ${CMAKE_SOURCE_DIR}/src/core/types.hpp)

function(millsim_pch target)
  if(MILLSIM_PCH)
    target_precompile_headers(${target} PRIVATE ${MILLSIM_PCH_HEADERS} ${ARGN})
    # nlohmann/json is on the include path of the targets below the core only through
    # their links; the core needs it for the header too.
    target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  endif()
endfunction()
