# yade_ext: the YADE-independent core (always) and the YADE plugin (when YADE headers are given).
#
#   cmake -S yade_ext -B build -DYADE_SOURCE_DIR=<yade source tree>   # headers: core/, lib/, pkg/
#
# The plugin's compile defines come from the installed YADE's yade.config (cmake/yade_features.py),
# never from a hand-written list: a wrong define silently shifts class members.
cmake_minimum_required(VERSION 3.18)
project(yade_ext CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(YADE_EXT_TESTS "Build the C++ unit tests of the core (GoogleTest)" ON)
option(YADE_EXT_BENCH "Build the core benchmark (needs CGAL for the alpha-shape comparison)" ON)
set(YADE_SOURCE_DIR "" CACHE PATH "YADE source tree whose headers the plugin compiles against (empty: core only)")
set(YADE_LIB_DIR "/usr/lib/x86_64-linux-gnu/yade-double" CACHE PATH "Installed YADE's libDir (holds libyade.so and py/yade/config.py)")
set(YADE_PYTHON "/usr/bin/python3.11" CACHE FILEPATH "Python used to read YADE's config")

# --- core: plain C++17, no YADE include
add_library(bnd_core STATIC core/boundary.cpp core/contour.cpp core/weak_periodic.cpp core/seam_contact.cpp core/seam_layers.cpp)
target_include_directories(bnd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_compile_options(bnd_core PRIVATE -Wall -Wextra)
# the identification's O(N) loops run on YADE's OpenMP threads (-j); the result is the serial one at any count
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(bnd_core PUBLIC OpenMP::OpenMP_CXX)
endif()

if(YADE_EXT_TESTS)
  find_package(GTest REQUIRED)
  add_executable(core_tests ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/test_boundary.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/test_weak_periodic.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/test_seam_contact.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/test_contour.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/test_seam_layers.cpp)
  target_link_libraries(core_tests PRIVATE bnd_core GTest::gtest_main)
  enable_testing()
  add_test(NAME core_tests COMMAND core_tests)

  # Randomised fuzz test of the core under AddressSanitizer and UndefinedBehaviorSanitizer. The core is
  # compiled a second time (bnd_core_san) so that bnd_core and the plugin stay unsanitized.
  # float-cast-overflow is not part of gcc's "undefined" group; the grid's double->int casts need it.
  option(YADE_EXT_SANITIZE "Build fuzz_core (ASan+UBSan) and register the fuzz_core_short test" ON)
  if(YADE_EXT_SANITIZE)
    find_package(Threads REQUIRED)
    set(_san -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_library(bnd_core_san STATIC core/boundary.cpp core/contour.cpp core/weak_periodic.cpp core/seam_contact.cpp core/seam_layers.cpp)
    target_include_directories(bnd_core_san PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
    target_compile_options(bnd_core_san PRIVATE -Wall -Wextra -O1 -g PUBLIC ${_san})
    target_link_options(bnd_core_san PUBLIC ${_san})
    add_executable(fuzz_core ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/fuzz_core.cpp)
    target_link_libraries(fuzz_core PRIVATE bnd_core_san Threads::Threads)
    # CI size: 1e5 sets; the long run is documented at the top of fuzz_core.cpp
    add_test(NAME fuzz_core_short COMMAND fuzz_core --sets 100000 --seed 1)
    set_tests_properties(fuzz_core_short PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "fuzz: [0-9]+ passed, 0 failed"
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
  endif()
endif()

if(YADE_EXT_BENCH)
  find_package(CGAL QUIET)
  add_executable(bench_boundary ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_boundary.cpp)
  target_link_libraries(bench_boundary PRIVATE bnd_core)
  if(CGAL_FOUND)
    target_compile_definitions(bench_boundary PRIVATE WITH_CGAL CGAL_DISABLE_ROUNDING_MATH_CHECK)
    target_link_libraries(bench_boundary PRIVATE CGAL::CGAL)
  endif()
endif()

# --- plugin
if(YADE_SOURCE_DIR)
  if(NOT EXISTS "${YADE_SOURCE_DIR}/core/Scene.hpp")
    message(FATAL_ERROR "YADE_SOURCE_DIR=${YADE_SOURCE_DIR} holds no core/Scene.hpp")
  endif()
  execute_process(COMMAND ${YADE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/yade_features.py ${YADE_LIB_DIR}
                  OUTPUT_VARIABLE _feat RESULT_VARIABLE _rc ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "Reading YADE's features failed: ${_err}")
  endif()
  string(REPLACE "\n" ";" _feat "${_feat}")
  set(YADE_DEFINES "")
  set(YADE_FLAGS "")
  foreach(_line IN LISTS _feat)
    if(_line MATCHES "^DEFINE (.*)$")
      string(REGEX REPLACE "^-D" "" _d "${CMAKE_MATCH_1}")
      list(APPEND YADE_DEFINES "${_d}")
    elseif(_line MATCHES "^FLAG (.*)$")
      list(APPEND YADE_FLAGS "${CMAKE_MATCH_1}")
    elseif(_line MATCHES "^VERSION (.*)$")
      set(YADE_RUNTIME_VERSION "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  message(STATUS "YADE runtime ${YADE_RUNTIME_VERSION}; defines: ${YADE_DEFINES}; flags: ${YADE_FLAGS}")

  set(_plugin_src engines/BoundaryIdentifier.cpp engines/WeakPeriodicEngine.cpp engines/BoundaryPressure.cpp engines/AbiCheck.cpp)
  # ABI shim: only when the headers declare what the runtime lacks
  set(_shim_src "")
  file(STRINGS "${YADE_SOURCE_DIR}/core/Cell.hpp" _decl REGEX "bodyFluctuationVelPy")
  execute_process(COMMAND nm -DC --defined-only ${YADE_LIB_DIR}/libyade.so OUTPUT_VARIABLE _syms)
  string(FIND "${_syms}" "Cell::bodyFluctuationVelPy" _has)
  if(_decl AND _has EQUAL -1)
    message(STATUS "Headers newer than runtime: compiling engines/CellShim.cpp")
    set(_shim_src engines/CellShim.cpp)
    list(APPEND _plugin_src ${_shim_src})
  endif()

  # Include paths of what YADE's headers include, found on this machine rather than written in: Eigen, the
  # Python that runs YADE (YADE_PYTHON), and MPI when the runtime was built with it (YADE_MPI: Scene.hpp
  # then includes mpi.h). Nothing the engines include needs VTK's headers.
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  execute_process(COMMAND ${YADE_PYTHON} -c "import sysconfig; print(sysconfig.get_paths()['include'])"
                  OUTPUT_VARIABLE YADE_PYTHON_INCLUDE OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR NOT EXISTS "${YADE_PYTHON_INCLUDE}/Python.h")
    message(FATAL_ERROR "No Python.h for ${YADE_PYTHON} (got '${YADE_PYTHON_INCLUDE}'): install its development headers")
  endif()
  set(_yade_includes ${YADE_SOURCE_DIR} ${YADE_PYTHON_INCLUDE})
  if("YADE_MPI" IN_LIST YADE_DEFINES)
    find_package(MPI REQUIRED COMPONENTS CXX)
    list(APPEND _yade_includes ${MPI_CXX_INCLUDE_DIRS})
  endif()
  # the headers' version, from the source tree's folder name (trunk-<version>) when it has one
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+[a-z]*" YADE_HEADERS_VERSION "${YADE_SOURCE_DIR}")
  message(STATUS "YADE headers ${YADE_HEADERS_VERSION} (${YADE_SOURCE_DIR}), runtime ${YADE_RUNTIME_VERSION} "
                 "(${YADE_LIB_DIR}); includes: ${_yade_includes}")

  # one YADE plugin: the same defines, flags and include paths as the runtime, YADE's symbols resolved at load
  # time against what YADE has loaded (RTLD_GLOBAL)
  function(yade_plugin target)
    add_library(${target} SHARED ${ARGN})
    target_compile_definitions(${target} PRIVATE ${YADE_DEFINES})
    target_compile_options(${target} PRIVATE ${YADE_FLAGS} -Wno-deprecated-declarations)
    target_include_directories(${target} SYSTEM PRIVATE ${_yade_includes})
    target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  endfunction()

  yade_plugin(yade_ext ${_plugin_src})
  target_link_libraries(yade_ext PRIVATE bnd_core)
  # test-only: the ABI probe engine, loaded by the tests' prefix (scripts/setup: build/prefix-tests) only
  option(YADE_EXT_TEST_PLUGIN "Build libyade_ext_probe.so, the tests' ABI probe plugin" ON)
  if(YADE_EXT_TEST_PLUGIN)
    yade_plugin(yade_ext_probe ${CMAKE_CURRENT_SOURCE_DIR}/../tests/plugin/ExtAbiProbe.cpp ${_shim_src})
  endif()
endif()
