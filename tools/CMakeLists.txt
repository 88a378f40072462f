# tools: the `syncseg` command-line program and its support library.
#
# syncseg_tools holds everything the program does except building the CLI11 App:
# scene loading (schema-checked TOML), CSV/figure output, progress reporting and one
# file per subcommand. All I/O of the project lives here; core/ps_analysis/edmd do none.
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)  # phase-diagram runs its points on several threads
# MPI (Debian's Open MPI, libopenmpi-dev): `mpirun -n N syncseg phase-diagram` hands the runs
# to ranks. Optional: without it the program is the same but for that.
# The C API, called from C++ (the project enables no C compiler; MPI's C++ bindings skipped).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  option(SYNCSEG_MPI "phase-diagram runs on MPI ranks under mpirun" ON)
else()
  option(SYNCSEG_MPI "phase-diagram runs on MPI ranks under mpirun" OFF)
  message(STATUS "syncseg: MPI not found: phase-diagram runs on threads and shards only "
                 "(apt-get install libopenmpi-dev openmpi-bin for mpirun)")
endif()
if(SYNCSEG_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "SYNCSEG_MPI=ON but MPI was not found: install libopenmpi-dev")
endif()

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
configure_file(src/cli/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/syncseg/tools/cli/version.hpp @ONLY)

# One library in layers; each layer includes only the layers listed before it (checked by
# tests/tools/tools_layers_test): cli → io → scene → figures → run → observers → jobs →
# report → commands.
add_library(syncseg_tools STATIC
  # cli/: the program's conventions: errors and exit codes, text, the run's identity, progress.
  src/cli/text.cpp
  src/cli/cli.cpp
  src/cli/progress.cpp
  src/cli/signals.cpp
  # io/: file formats: CSV with # headers, JSON, extended XYZ, all-or-nothing output batches.
  src/io/run_info.cpp
  src/io/csv.cpp
  src/io/xyz.cpp
  src/io/file.cpp
  src/io/output.cpp
  src/io/gnuplot.cpp
  src/io/temporaries.cpp
  # scene/: the TOML document, the key schema, and each family of subcommands' scene.
  src/scene/schema.cpp
  src/scene/scene_document.cpp
  src/scene/scene_flags.cpp
  src/scene/output_location.cpp
  src/scene/bounce_scene.cpp
  src/scene/ps_scene.cpp
  src/scene/simulate_scene.cpp
  # figures/: gnuplot figures.
  src/figures/altitude.cpp
  src/figures/regions.cpp
  src/figures/simulate.cpp
  # run/: carrying simulations through: checkpoints.
  src/run/checkpoint.cpp
  src/run/folder_lock.cpp
  # observers/: one binding per edmd observer of `simulate` (keys, reading, runs, checkpoint, outputs).
  src/observers/binding.cpp
  src/observers/observers.cpp
  src/observers/snapshots.cpp
  src/observers/collision_angles.cpp
  src/observers/plate_phases.cpp
  src/observers/segregation.cpp
  # jobs/: many independent runs (a sweep's) on threads, MPI ranks or shards, with their results collected.
  src/jobs/jobs.cpp
  src/jobs/distributed.cpp
  # report/: the cases the reports run (the tests run the same ones).
  src/report/stability_cases.cpp
  # commands/: one file (or folder) per subcommand: flags -> scene -> library -> outputs.
  src/commands/bounce.cpp
  src/commands/window.cpp
  src/commands/orbit.cpp
  src/commands/windows_map.cpp
  src/commands/fig3.cpp
  src/commands/simulate/outputs.cpp
  src/commands/simulate/simulate.cpp
  src/commands/phase_diagram.cpp
  src/commands/phase_diagram/cost_model.cpp
  src/commands/phase_diagram/prediction.cpp
  src/commands/bench/bench.cpp
  src/commands/bench/contact_reference.cpp
  src/commands/bench/core.cpp
  src/commands/bench/ps.cpp
  src/commands/bench/edmd.cpp
  src/commands/report/report.cpp
  src/commands/report/accuracy.cpp
  src/commands/report/accuracy_common.cpp
  src/commands/report/accuracy_core.cpp
  src/commands/report/accuracy_ps.cpp
  src/commands/report/accuracy_attractor.cpp
  src/commands/report/accuracy_edmd.cpp
  src/commands/report/accuracy_statistics.cpp
  src/commands/bench/python.cpp
  src/commands/report/stability.cpp
  src/commands/bench/sweep.cpp)
target_compile_features(syncseg_tools PUBLIC cxx_std_20)
# Headers are included as "syncseg/tools/<layer>/<file>.hpp", apart from the libraries'
# "syncseg/core/...", "syncseg/edmd/...".
target_include_directories(syncseg_tools
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(syncseg_tools
  PUBLIC syncseg::core syncseg::ps_analysis syncseg::edmd CLI11::CLI11 tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE $<BUILD_INTERFACE:syncseg_build_flags>)

if(SYNCSEG_MPI)
  target_compile_definitions(syncseg_tools PRIVATE SYNCSEG_HAVE_MPI=1)
  target_link_libraries(syncseg_tools PRIVATE MPI::MPI_CXX)
endif()

add_executable(syncseg src/main.cpp)
target_link_libraries(syncseg PRIVATE syncseg_tools $<BUILD_INTERFACE:syncseg_build_flags>)
install(TARGETS syncseg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The Python module (tools/python/): on when pybind11 and numpy are found. Not under the
# sanitizers: an instrumented extension needs the ASan runtime preloaded into python3.
option(SYNCSEG_PYTHON "Build the syncseg Python module (pybind11-dev, python3-numpy)" ON)
if(SYNCSEG_PYTHON AND SYNCSEG_SANITIZE)
  message(STATUS "syncseg Python module: off under SYNCSEG_SANITIZE")
elseif(SYNCSEG_PYTHON)
  add_subdirectory(python)
endif()
