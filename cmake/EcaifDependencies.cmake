# Third-party packages, all from Debian 12 (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# tinyxml2 (Debian libtinyxml2-dev): the cell's MJCF document is composed with it (sim/cell.h).
find_package(tinyxml2 REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# OpenSSL's libcrypto (Debian libssl-dev): SHA-256 of the resolved scenario in manifest.json.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# libcsv (Debian libcsv-dev): an RFC 4180 CSV parser, for reading result files back.
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIBRARY csv REQUIRED)
add_library(ecaif_csv INTERFACE)
target_include_directories(ecaif_csv SYSTEM INTERFACE ${CSV_INCLUDE_DIR})
target_link_libraries(ecaif_csv INTERFACE ${CSV_LIBRARY})

# OMPL 1.5.2 has no imported target and its OMPL_LIBRARIES names boost libraries that
# libompl-dev does not install: link libompl.so alone.
find_path(OMPL_INCLUDE_DIR ompl/config.h PATH_SUFFIXES ompl-1.5 REQUIRED)
find_library(OMPL_LIBRARY ompl REQUIRED)
find_package(Boost REQUIRED)
add_library(ecaif_ompl INTERFACE)
target_include_directories(ecaif_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIR} ${Boost_INCLUDE_DIRS})
target_link_libraries(ecaif_ompl INTERFACE ${OMPL_LIBRARY})

if(ECAIF_WITH_OSMESA)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
  find_library(OSMESA_LIBRARY OSMesa REQUIRED)
  add_library(ecaif_osmesa INTERFACE)
  target_include_directories(ecaif_osmesa SYSTEM INTERFACE ${OSMESA_INCLUDE_DIR})
  target_link_libraries(ecaif_osmesa INTERFACE ${OSMESA_LIBRARY})
  target_compile_definitions(ecaif_osmesa INTERFACE ECAIF_WITH_OSMESA=1)
endif()

if(ECAIF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ECAIF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The Python package (python/): Debian's python3-dev and pybind11-dev (python3-pybind11), with
# numpy and pytest for its tests. Missing ones turn it off quietly (ECAIF_PYTHON_FOUND). The
# Debian interpreter is preferred, since its numpy is the one scripts/setup installs. Sanitizer
# and fuzzing builds leave it out: an instrumented extension module cannot be loaded by an
# interpreter that does not load the sanitizer runtime first.
set(ECAIF_PYTHON_FOUND OFF)
if(ECAIF_BUILD_PYTHON AND NOT ECAIF_SANITIZE AND NOT ECAIF_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(ECAIF_PYTHON_FOUND ON)
  endif()
endif()
