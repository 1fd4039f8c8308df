cmake_minimum_required(VERSION 3.25)
project(equibal VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# A debug build checks every index: Eigen's asserts are on without NDEBUG, and libstdc++'s assertions check
# operator[] of std::vector, std::array and std::span (issue 23: no fixed size a larger linkage can overrun
# unnoticed). .ci/run runs the core tests in such a build.
add_compile_definitions($<$<CONFIG:Debug>:_GLIBCXX_ASSERTIONS>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(benchmark REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO_PANGO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg pangocairo libpng)

function(equibal_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # The libraries are linked into the Python module (a shared object) as well as into the executables:
  # position-independent, without semantic interposition so that GCC inlines and optimises them as it
  # does the executables' -fPIE code.
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()

# The description of a solved problem (and the problem's inputs): the one thing of core that writers and
# renderers see. Its include root holds copies of these headers only, so that src/io and src/render cannot
# include the solver's kinematics, dynamics or Davies headers even by mistake (docs/design.md).
set(EQUIBAL_DESCRIPTION_HEADERS mechanism.hpp planar.hpp planar_linkage.hpp values.hpp summary.hpp solution.hpp)
set(EQUIBAL_DESCRIPTION_ROOT ${CMAKE_BINARY_DIR}/description)
foreach(header ${EQUIBAL_DESCRIPTION_HEADERS})
  configure_file(src/core/${header} ${EQUIBAL_DESCRIPTION_ROOT}/core/${header} COPYONLY)
endforeach()
add_library(equibal_description src/core/mechanism.cpp src/core/planar_linkage.cpp src/core/solution.cpp src/core/summary.cpp)
target_include_directories(equibal_description PUBLIC ${EQUIBAL_DESCRIPTION_ROOT})
target_link_libraries(equibal_description PUBLIC Eigen3::Eigen)
equibal_target_defaults(equibal_description)

# The physics: Eigen and NLopt only.
add_library(equibal_core
  src/core/equimomental.cpp
  src/core/kinematics.cpp
  src/core/davies.cpp
  src/core/model.cpp
  src/core/slider_crank.cpp
  src/core/four_bar.cpp
  src/core/planar_model.cpp
  src/core/dynamics.cpp
  src/core/objective.cpp
  src/core/optimize.cpp
  src/core/balance.cpp
  src/core/describe.cpp)
target_include_directories(equibal_core PUBLIC src)
target_link_libraries(equibal_core PUBLIC equibal_description NLopt::nlopt)
equibal_target_defaults(equibal_core)

# Mechanism files in, results out: it reads the description only. Its users (main, tests) write
# "io/results.hpp" from the src root. The paper's case is embedded from examples/paper.toml.
file(READ ${CMAKE_SOURCE_DIR}/examples/paper.toml EQUIBAL_PAPER_TOML)
configure_file(src/io/paper_toml.hpp.in ${CMAKE_BINARY_DIR}/generated/io/paper_toml.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/paper.toml)
add_library(equibal_io
  src/io/mechanism_file.cpp
  src/io/mechanism_document.cpp
  src/io/messages.cpp
  src/io/output_transaction.cpp
  src/io/results.cpp
  src/io/toml_nesting.cpp)
target_include_directories(equibal_io PRIVATE ${CMAKE_BINARY_DIR}/generated INTERFACE src)
target_link_libraries(equibal_io PUBLIC equibal_description
                                 PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(equibal_io PUBLIC EQUIBAL_VERSION="${PROJECT_VERSION}")
equibal_target_defaults(equibal_io)

# Figures on Cairo + Pango: it reads the description only, like io. Its users write "render/figures/figures.hpp"; its sources sit in plot/ (the plot layer) and figures/.
add_library(equibal_render
  src/render/plot/numbers.cpp
  src/render/plot/text.cpp
  src/render/plot/plot.cpp
  src/render/plot/linkage_parts.cpp
  src/render/figures/figure.cpp
  src/render/figures/figures.cpp
  src/render/figures/label_placement.cpp
  src/render/figures/pgfplots.cpp)
target_include_directories(equibal_render INTERFACE src)
target_link_libraries(equibal_render PUBLIC equibal_description PkgConfig::CAIRO_PANGO PRIVATE Threads::Threads)
equibal_target_defaults(equibal_render)

# Animations: OpenGL off-screen (EGL surfaceless or OSMesa, both opened with dlopen at run time so that the
# binary links neither libGL nor libOpenGL and starts where only one exists; their headers are optional at
# build time), the figures' Cairo/Pango layer for overlays, FFmpeg's libraries for MP4 and GIF. Reads the
# description only. Its users write "render/animation/animation.hpp".
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavfilter libswscale libavutil)
add_library(equibal_animation
  src/render/animation/gl/dynamic_library.cpp
  src/render/animation/gl/functions.cpp
  src/render/animation/gl/context.cpp
  src/render/animation/gl/egl_context.cpp
  src/render/animation/gl/osmesa_context.cpp
  src/render/animation/gl/shapes.cpp
  src/render/animation/gl/shaders.cpp
  src/render/animation/gl/shape_renderer.cpp
  src/render/animation/animation_scene.cpp
  src/render/animation/animation_frame.cpp
  src/render/animation/animation_encoders.cpp
  src/render/animation/animation.cpp)
target_include_directories(equibal_animation INTERFACE src)
target_link_libraries(equibal_animation PUBLIC equibal_description equibal_render
                                        PRIVATE PkgConfig::FFMPEG fmt::fmt Threads::Threads ${CMAKE_DL_LIBS})
equibal_target_defaults(equibal_animation)

# The reports (issue 10): what they say (report.cpp), report.html from the mustache templates in templates/
# (compiled in), report.pdf drawn with Cairo. Like render, it reads the description only.
find_path(KAINJOW_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
set(EQUIBAL_TEMPLATES report.html.mustache table.mustache blocks.mustache figure.mustache summary.mustache report.css)
foreach(template ${EQUIBAL_TEMPLATES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/templates/${template})
endforeach()
file(READ ${CMAKE_SOURCE_DIR}/templates/report.html.mustache EQUIBAL_REPORT_HTML)
file(READ ${CMAKE_SOURCE_DIR}/templates/table.mustache EQUIBAL_TABLE_PARTIAL)
file(READ ${CMAKE_SOURCE_DIR}/templates/blocks.mustache EQUIBAL_BLOCKS_PARTIAL)
file(READ ${CMAKE_SOURCE_DIR}/templates/figure.mustache EQUIBAL_FIGURE_PARTIAL)
file(READ ${CMAKE_SOURCE_DIR}/templates/summary.mustache EQUIBAL_SUMMARY_TEMPLATE)
file(READ ${CMAKE_SOURCE_DIR}/templates/report.css EQUIBAL_REPORT_CSS)
configure_file(src/render/report/report_templates.hpp.in ${CMAKE_BINARY_DIR}/generated/render/report_templates.hpp @ONLY)
add_library(equibal_report
  src/render/report/report_text.cpp
  src/render/report/report.cpp
  src/render/report/report_html.cpp
  src/render/report/pdf_math.cpp
  src/render/report/report_pdf.cpp)
target_include_directories(equibal_report PRIVATE ${CMAKE_BINARY_DIR}/generated ${KAINJOW_MUSTACHE_INCLUDE_DIR} INTERFACE src)
target_link_libraries(equibal_report PUBLIC equibal_render PRIVATE PkgConfig::FONTCONFIG fmt::fmt)
equibal_target_defaults(equibal_report)

# equibal run: the stages from a mechanism file to the reports, with their timing and progress (src/cli).
# A library so that the tests can run it in-process and make a stage fail.
add_library(equibal_run src/cli/run.cpp src/cli/commands.cpp src/cli/progress.cpp src/cli/options.cpp src/cli/command_line.cpp src/cli/estimate.cpp)
target_include_directories(equibal_run PRIVATE ${CMAKE_BINARY_DIR}/generated INTERFACE src)
target_link_libraries(equibal_run PUBLIC equibal_core equibal_io equibal_report equibal_animation PRIVATE CLI11::CLI11 fmt::fmt)
equibal_target_defaults(equibal_run)

add_executable(equibal src/cli/main.cpp)
target_link_libraries(equibal PRIVATE equibal_core equibal_io equibal_render equibal_animation equibal_run CLI11::CLI11 fmt::fmt)
equibal_target_defaults(equibal)
# Build time: main only parses options and prints, and the tests only check; the work they call is in the
# libraries, built with the full Release optimisation. -O1 here saves a third of their compile time.
set(EQUIBAL_LIGHT_OPTIMISATION $<$<CONFIG:Release>:-O1>)
target_compile_options(equibal PRIVATE ${EQUIBAL_LIGHT_OPTIMISATION})

add_executable(equibal-bench src/bench/bench.cpp)
target_link_libraries(equibal-bench PRIVATE equibal_core equibal_io equibal_render equibal_animation benchmark::benchmark)
target_compile_definitions(equibal-bench PRIVATE EQUIBAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
equibal_target_defaults(equibal-bench)

# The Python module (issue 24): `import equibal` with build/python on PYTHONPATH (README). Built against
# Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE says otherwise: apt installs NumPy, pytest and
# matplotlib for that interpreter, and a python3 earlier on PATH (a pyenv one) may have none of them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
set(EQUIBAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(equibal_python MODULE NO_EXTRAS src/python/module.cpp src/python/solution.cpp
                     src/python/worker_pool.cpp)
set_target_properties(equibal_python PROPERTIES OUTPUT_NAME equibal LIBRARY_OUTPUT_DIRECTORY ${EQUIBAL_PYTHON_DIR})
target_link_libraries(equibal_python PRIVATE equibal_core equibal_io equibal_report equibal_animation equibal_run
                                             fmt::fmt)
target_include_directories(equibal_python PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_features(equibal_python PRIVATE cxx_std_20)
target_compile_options(equibal_python PRIVATE -Wall -Wextra)

enable_testing()
include(Catch)
# Two test executables. equibal-core-tests: the solver's and the input's tests; it links core and io only,
# so each of its test cases starts in milliseconds and `ctest -L core` is the fast subset (README).
# equibal-tests: everything else (figures, animation, reports, the command line end to end).
set(EQUIBAL_CORE_TEST_NAMES kinematics dynamics equimomental objective optimize global io robust_io
                            robust_optimize solution summary four_bar_reference four_bar toml_nesting planar)
list(TRANSFORM EQUIBAL_CORE_TEST_NAMES PREPEND ${CMAKE_SOURCE_DIR}/tests/test_ OUTPUT_VARIABLE EQUIBAL_CORE_TEST_SOURCES)
list(TRANSFORM EQUIBAL_CORE_TEST_SOURCES APPEND .cpp)
file(GLOB EQUIBAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.cpp)
list(REMOVE_ITEM EQUIBAL_TEST_SOURCES ${EQUIBAL_CORE_TEST_SOURCES})
add_library(equibal_test_main OBJECT tests/main.cpp)  # Catch2's runner, compiled once for both
target_link_libraries(equibal_test_main PRIVATE Catch2::Catch2)
target_compile_options(equibal_test_main PRIVATE ${EQUIBAL_LIGHT_OPTIMISATION})
add_executable(equibal-tests ${EQUIBAL_TEST_SOURCES})
target_link_libraries(equibal-tests PRIVATE equibal_core equibal_io equibal_render equibal_animation equibal_report equibal_run
                                            Catch2::Catch2 nlohmann_json::nlohmann_json fmt::fmt PkgConfig::FFMPEG)
add_dependencies(equibal-tests equibal)
add_executable(equibal-core-tests ${EQUIBAL_CORE_TEST_SOURCES})
target_link_libraries(equibal-core-tests PRIVATE equibal_core equibal_io Catch2::Catch2 nlohmann_json::nlohmann_json fmt::fmt)
# The nesting scan's test reads the tree toml++ builds: toml++ as a shared library (which equibal_io links
# in), as io compiles it; without the precompiled header, whose flags are the other tests'.
set_source_files_properties(${CMAKE_SOURCE_DIR}/tests/test_toml_nesting.cpp PROPERTIES
                            COMPILE_DEFINITIONS "TOML_HEADER_ONLY=0;TOML_SHARED_LIB=1" SKIP_PRECOMPILE_HEADERS ON)
# -pthread, as Cairo's and Pango's pkg-config flags give equibal-tests: the precompiled header is shared only
# between targets compiled with the same flags.
target_compile_options(equibal-core-tests PRIVATE -pthread)
foreach(tests equibal-tests equibal-core-tests)
  target_sources(${tests} PRIVATE $<TARGET_OBJECTS:equibal_test_main>)
  target_compile_definitions(${tests} PRIVATE
    EQUIBAL_EXECUTABLE="$<TARGET_FILE:equibal>"
    EQUIBAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  equibal_target_defaults(${tests})
  target_compile_options(${tests} PRIVATE ${EQUIBAL_LIGHT_OPTIMISATION})
endforeach()
# Catch2, Eigen and JSON are parsed once for all test files of both executables.
target_precompile_headers(equibal-tests PRIVATE <catch2/catch.hpp> <Eigen/Dense> <nlohmann/json.hpp>)
target_precompile_headers(equibal-core-tests REUSE_FROM equibal-tests)
# Each Catch2 test case is its own CTest test, run with -w NoAssertions so that a test case that checks
# nothing fails. A test case that lacks a GL backend or a tool here prints "EQUIBAL-SKIPPED: <reason>"
# (tests/support.hpp) and CTest reports it as skipped; under CI=true it fails instead. Labels: core
# (ctest -L core) and outputs.
foreach(tests equibal-core-tests equibal-tests)
  string(REGEX REPLACE "^equibal-core-tests$" "core" label ${tests})
  string(REGEX REPLACE "^equibal-tests$" "outputs" label ${label})
  catch_discover_tests(${tests} EXTRA_ARGS -w NoAssertions
                       PROPERTIES LABELS ${label} SKIP_REGULAR_EXPRESSION "EQUIBAL-SKIPPED: ")
endforeach()

# The Python module's tests (pytest, one CTest test per file) and examples/study.py, run by `ctest` with the
# rest (label python). They compare the module with the command line, so they get its path; pytest writes no
# cache into the source tree.
file(GLOB EQUIBAL_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
set(EQUIBAL_PYTHON_ENVIRONMENT PYTHONPATH=${EQUIBAL_PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1 EQUIBAL_EXECUTABLE=$<TARGET_FILE:equibal>
                               EQUIBAL_SOURCE_DIR=${CMAKE_SOURCE_DIR})
foreach(test ${EQUIBAL_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${EQUIBAL_PYTHON_ENVIRONMENT}"
                       SKIP_REGULAR_EXPRESSION "EQUIBAL-SKIPPED: ")
endforeach()
add_test(NAME python.example_study
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/study.py --out ${CMAKE_BINARY_DIR}/study/study.png)
set_tests_properties(python.example_study PROPERTIES LABELS python ENVIRONMENT "${EQUIBAL_PYTHON_ENVIRONMENT}")

# The libFuzzer target of the mechanism-file parser, where the compiler is clang (README "Robustness").
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(tests/fuzz)
endif()
