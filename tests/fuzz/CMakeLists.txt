# The libFuzzer target of the mechanism-file parser (clang only; see README "Robustness"). The parser and
# the solver are compiled into it again, instrumented for coverage, AddressSanitizer and UBSan.
set(EQUIBAL_FUZZ_SOURCES
  fuzz_mechanism_file.cpp
  ${CMAKE_SOURCE_DIR}/src/io/mechanism_file.cpp
  ${CMAKE_SOURCE_DIR}/src/io/messages.cpp
  ${CMAKE_SOURCE_DIR}/src/io/toml_nesting.cpp
  ${CMAKE_SOURCE_DIR}/src/core/mechanism.cpp
  ${CMAKE_SOURCE_DIR}/src/core/solution.cpp
  ${CMAKE_SOURCE_DIR}/src/core/summary.cpp
  ${CMAKE_SOURCE_DIR}/src/core/equimomental.cpp
  ${CMAKE_SOURCE_DIR}/src/core/kinematics.cpp
  ${CMAKE_SOURCE_DIR}/src/core/davies.cpp
  ${CMAKE_SOURCE_DIR}/src/core/model.cpp
  ${CMAKE_SOURCE_DIR}/src/core/slider_crank.cpp
  ${CMAKE_SOURCE_DIR}/src/core/four_bar.cpp
  ${CMAKE_SOURCE_DIR}/src/core/planar_linkage.cpp
  ${CMAKE_SOURCE_DIR}/src/core/planar_model.cpp
  ${CMAKE_SOURCE_DIR}/src/core/dynamics.cpp
  ${CMAKE_SOURCE_DIR}/src/core/objective.cpp
  ${CMAKE_SOURCE_DIR}/src/core/optimize.cpp
  ${CMAKE_SOURCE_DIR}/src/core/balance.cpp)
add_executable(equibal-fuzz-mechanism ${EQUIBAL_FUZZ_SOURCES})
target_include_directories(equibal-fuzz-mechanism PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(equibal-fuzz-mechanism PRIVATE Eigen3::Eigen NLopt::nlopt tomlplusplus::tomlplusplus fmt::fmt)
target_compile_features(equibal-fuzz-mechanism PRIVATE cxx_std_20)
set(EQUIBAL_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(equibal-fuzz-mechanism PRIVATE ${EQUIBAL_FUZZ_FLAGS} -g -O1 -Wall -Wextra -Wpedantic)
target_link_options(equibal-fuzz-mechanism PRIVATE ${EQUIBAL_FUZZ_FLAGS})

# A short smoke run in ctest: every seed once (the long runs are by hand, README).
add_test(NAME fuzz_mechanism_file_seed_corpus
         COMMAND equibal-fuzz-mechanism -runs=0 -dict=${CMAKE_CURRENT_SOURCE_DIR}/toml.dict
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# The libFuzzer target of the command line (issue 14): the strict option parser, instrumented; the render
# and animation libraries it asks for presets, formats and GL backends are linked as built.
add_executable(equibal-fuzz-options
  fuzz_options.cpp
  ${CMAKE_SOURCE_DIR}/src/cli/options.cpp
  ${CMAKE_SOURCE_DIR}/src/cli/command_line.cpp
  ${CMAKE_SOURCE_DIR}/src/io/messages.cpp)
target_include_directories(equibal-fuzz-options PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(equibal-fuzz-options PRIVATE equibal_render equibal_animation CLI11::CLI11 fmt::fmt)
target_compile_definitions(equibal-fuzz-options PRIVATE EQUIBAL_VERSION="${PROJECT_VERSION}")
target_compile_features(equibal-fuzz-options PRIVATE cxx_std_20)
target_compile_options(equibal-fuzz-options PRIVATE ${EQUIBAL_FUZZ_FLAGS} -g -O1 -Wall -Wextra -Wpedantic)
target_link_options(equibal-fuzz-options PRIVATE ${EQUIBAL_FUZZ_FLAGS})
add_test(NAME fuzz_options_seed_corpus
         COMMAND equibal-fuzz-options -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus_options)
