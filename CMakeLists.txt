cmake_minimum_required(VERSION 3.25)
project(egads VERSION 0.4.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The project is always built on the machine that runs it, so native code is
# the default; turn it off to build a portable binary.
option(EGADS_NATIVE "Compile with -march=native" ON)
option(EGADS_BUILD_TESTS "Build the Catch2 test suite" ON)
option(EGADS_BUILD_PYTHON "Build the Python binding (pybind11): build/python/egads" ON)
if(EGADS_BUILD_PYTHON)
  # The static libraries go into a shared Python module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# OpenCV 4.6 headers mix enum types, which C++20 flags on every include.
# Designated initializers that leave members at their defaults are intended;
# GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512 code.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-deprecated-enum-enum-conversion
                    -Wno-missing-field-initializers -Wno-maybe-uninitialized)
if(EGADS_NATIVE)
  add_compile_options(-march=native)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(pugixml REQUIRED)

# SUMO ships no CMake config: find its libraries and headers by hand.
find_library(SUMOCPP_LIBRARY sumocpp REQUIRED)
find_library(TRACICPP_LIBRARY tracicpp REQUIRED)
find_path(LIBSUMO_INCLUDE_DIR libsumo/libsumo.h REQUIRED)
add_library(sumo_libs INTERFACE)
target_include_directories(sumo_libs INTERFACE ${LIBSUMO_INCLUDE_DIR})
target_link_libraries(sumo_libs INTERFACE ${SUMOCPP_LIBRARY} ${TRACICPP_LIBRARY})

if(EGADS_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_library(egads_catch_main OBJECT tests/catch_main.cpp)
  target_link_libraries(egads_catch_main PUBLIC Catch2::Catch2)
endif()

# One static library per subsystem (src/<name>/*.cpp, headers in
# include/egads/<name>/) and one test binary per subsystem (tests/<name>/*.cpp).
# A dependency that is not a target is an error, not silently dropped.
function(egads_subsystem name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_library(egads_${name} STATIC ${sources})
  target_include_directories(egads_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  set(links)
  foreach(dep IN LISTS ARG_DEPS)
    if(NOT TARGET ${dep} AND NOT dep MATCHES "^-")
      message(FATAL_ERROR "egads_${name}: dependency '${dep}' is not a target")
    endif()
    list(APPEND links ${dep})
  endforeach()
  target_link_libraries(egads_${name} PUBLIC ${links})
  file(GLOB tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*.cpp)
  if(EGADS_BUILD_TESTS AND tests)
    add_executable(test_${name} ${tests} $<TARGET_OBJECTS:egads_catch_main>)
    target_link_libraries(test_${name} PRIVATE egads_${name} Catch2::Catch2)
    target_compile_definitions(test_${name} PRIVATE
      EGADS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      EGADS_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # Each test case runs in its own process: libsumo holds one simulation
    # per process. A test name with a ';' would be split into names that
    # match no test case and pass without running: that output fails.
    catch_discover_tests(test_${name} PROPERTIES TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "No test cases matched")
  endif()
endfunction()

# common is header-only (errors, seeds, atomic file writes).
add_library(egads_common INTERFACE)
target_include_directories(egads_common INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(egads_common INTERFACE nlohmann_json::nlohmann_json)
egads_subsystem(ad DEPS egads_common Eigen3::Eigen OpenMP::OpenMP_CXX)
egads_subsystem(nn DEPS egads_ad egads_common)
egads_subsystem(optim DEPS egads_nn egads_ad)
egads_subsystem(sim DEPS egads_common sumo_libs Eigen3::Eigen nlohmann_json::nlohmann_json pugixml::pugixml)
egads_subsystem(sense DEPS egads_sim egads_common Eigen3::Eigen ${OpenCV_LIBS} OpenMP::OpenMP_CXX)
egads_subsystem(env DEPS egads_sense egads_sim egads_common)
egads_subsystem(agent DEPS egads_env egads_nn egads_optim egads_ad)
egads_subsystem(demo DEPS egads_env egads_sense egads_sim egads_common Ceres::ceres HDF5::HDF5)
egads_subsystem(train DEPS egads_demo egads_agent egads_env egads_sense egads_sim egads_common)
egads_subsystem(bench DEPS egads_env egads_agent egads_optim egads_nn egads_ad)
egads_subsystem(cli DEPS egads_demo egads_train egads_env egads_sense egads_sim egads_agent
                egads_bench egads_nn egads_optim egads_ad CLI11::CLI11)

if(TARGET egads_cli)
  add_executable(egads src/egads_main.cpp)
  target_link_libraries(egads PRIVATE egads_cli)
  target_compile_definitions(egads PRIVATE EGADS_VERSION="${PROJECT_VERSION}")
  set_target_properties(egads PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The Python binding: build/python/egads (the package and its native
# module); PYTHONPATH=build/python python3 -c "import egads".
if(EGADS_BUILD_PYTHON AND TARGET egads_train)
  # The Debian interpreter, whose numpy (python3-numpy) install_deps.sh
  # installs, before any other python3 on PATH; -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(egads_python python/egads_module.cpp)
  target_link_libraries(egads_python PRIVATE egads_train)
  set_target_properties(egads_python PROPERTIES OUTPUT_NAME _egads
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/egads)
  add_custom_command(TARGET egads_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/python/egads/__init__.py
                             ${PROJECT_BINARY_DIR}/python/egads/__init__.py)
  if(EGADS_BUILD_TESTS AND TARGET egads)
    add_test(NAME "python: Gymnasium API, the same returns as egads drive, spaces, errors that name the argument"
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/test_env.py $<TARGET_FILE:egads>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties("python: Gymnasium API, the same returns as egads drive, spaces, errors that name the argument"
                         PROPERTIES TIMEOUT 300
                         ENVIRONMENT "SUMO_HOME=/usr/share/sumo;PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endif()
endif()

# The tools' scripts (tools/*.py) on hand-made input.
if(EGADS_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME "tools: departures.py puts each departure at the turn before it, counts sharp turns taken and missed, and names a bad CSV"
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/tools/test_departures.py ${PROJECT_SOURCE_DIR})
  endif()
endif()

# The CLI tests run the binary.
if(TARGET test_cli AND TARGET egads)
  add_dependencies(test_cli egads)
endif()

# The fault tests: scripts run on the built binary (egads, source dir, work
# dir); exit 77 means skipped.
function(egads_fault_test name script timeout)
  add_test(NAME "${name}"
           COMMAND ${PROJECT_SOURCE_DIR}/tests/faults/${script} $<TARGET_FILE:egads>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_data/${script}.d)
  set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${timeout}
                       ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
endfunction()
if(EGADS_BUILD_TESTS AND TARGET egads)
  # SIGKILL at every checkpoint rename and at metrics writes (strace), then
  # resume; the history must stay one. Skipped without strace.
  egads_fault_test("faults: a kill at any checkpoint rename or metrics write leaves a run that resumes to one history"
                   kill_during_checkpoint.sh 600)
  # Damaged inputs for every reader (net, routes, config, weights, state,
  # replay): truncations, byte flips, oversized tags; exit 0 or 2, never 1 or a signal.
  egads_fault_test("faults: damaged nets, routes, configs, checkpoints and replays exit 0 or 2, never 1 or a signal"
                   fuzz_readers.sh 900)
  # A study's training process killed by a signal is restarted from its
  # checkpoint and finishes with one history.
  egads_fault_test("faults: a study restarts a run killed by a signal from its checkpoint"
                   study_restarts_killed_run.sh 600)
  # Writes that fail (a full disk, as a file size limit): exit 2 naming the
  # file, the last checkpoint kept, and the run resumes to one history.
  egads_fault_test("faults: failing writes (full disk) stop a run with exit 2 and it resumes to one history"
                   write_failure.sh 600)
endif()
