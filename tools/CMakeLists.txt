# tools: the `syncseg` command-line program and its support library.
#
# syncseg_tools holds everything the program does except building the CLI11 App:
# scene loading (schema-checked TOML), CSV/figure output, progress reporting and one
# file per subcommand. All I/O of the project lives here; core/ps_analysis/edmd do none.
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)  # phase-diagram runs its points on several threads

# The version stamped into every output header: PROJECT_VERSION plus `git describe`
# when it is cheaply available at configure time (an empty string otherwise).
set(SYNCSEG_GIT_DESCRIBE "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE SYNCSEG_GIT_DESCRIBE
                  RESULT_VARIABLE syncseg_git_result
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT syncseg_git_result EQUAL 0)
    set(SYNCSEG_GIT_DESCRIBE "")
  endif()
endif()
configure_file(syncseg/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/syncseg/version.hpp @ONLY)

add_library(syncseg_tools STATIC
  syncseg/text.cpp
  syncseg/cli.cpp
  syncseg/schema.cpp
  syncseg/scene_document.cpp
  syncseg/run_info.cpp
  syncseg/csv.cpp
  syncseg/output.cpp
  syncseg/progress.cpp
  syncseg/figure.cpp
  syncseg/bounce_scene.cpp
  syncseg/ensemble.cpp
  syncseg/contact_reference.cpp
  syncseg/bounce.cpp
  syncseg/bench.cpp
  syncseg/bench_core.cpp
  syncseg/json.cpp
  syncseg/ps_scene.cpp
  syncseg/window.cpp
  syncseg/orbit.cpp
  syncseg/regions_figure.cpp
  syncseg/windows_map.cpp
  syncseg/fig3.cpp
  syncseg/bench_ps.cpp
  syncseg/xyz.cpp
  syncseg/simulate_scene.cpp
  syncseg/simulate_checkpoint.cpp
  syncseg/simulate_figures.cpp
  syncseg/simulate_outputs.cpp
  syncseg/simulate.cpp
  syncseg/phase_diagram.cpp
  syncseg/bench_edmd.cpp)
target_compile_features(syncseg_tools PUBLIC cxx_std_20)
# Headers are included as "syncseg/<file>.hpp" (core's are "syncseg/core/<file>.hpp").
target_include_directories(syncseg_tools
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(syncseg_tools
  PUBLIC syncseg::core syncseg::ps_analysis syncseg::edmd CLI11::CLI11 tomlplusplus::tomlplusplus fmt::fmt Threads::Threads
  PRIVATE $<BUILD_INTERFACE:syncseg_build_flags>)

add_executable(syncseg syncseg/main.cpp)
target_link_libraries(syncseg PRIVATE syncseg_tools $<BUILD_INTERFACE:syncseg_build_flags>)
install(TARGETS syncseg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
