# tests/tools: the syncseg program's support library, and the program end to end.
if(NOT TARGET syncseg_tools)
  return()  # SYNCSEG_BUILD_TOOLS=OFF
endif()

syncseg_add_test(tools_scene_test SOURCES tools_scene_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_csv_test SOURCES tools_csv_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_accuracy_test SOURCES tools_accuracy_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_output_test SOURCES tools_output_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_file_test SOURCES tools_file_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_jobs_test SOURCES tools_jobs_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_regression_integer_range_test SOURCES tools_regression_integer_range_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_regression_checkpoint_appended_test SOURCES tools_regression_checkpoint_appended_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_regression_scene_size_test SOURCES tools_regression_scene_size_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_signals_test SOURCES tools_signals_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_folder_lock_test SOURCES tools_folder_lock_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_regression_checkpoint_temporaries_test SOURCES tools_regression_checkpoint_temporaries_test.cpp
                 LIBS syncseg_tools)
syncseg_add_test(tools_regression_checkpoint_rename_error_test SOURCES tools_regression_checkpoint_rename_error_test.cpp
                 LIBS syncseg_tools)
syncseg_add_test(tools_contact_reference_test SOURCES tools_contact_reference_test.cpp LIBS syncseg_tools)
syncseg_add_test(tools_json_test SOURCES tools_json_test.cpp LIBS syncseg_tools)
# The stiff and extreme cases of `syncseg report stability`, through the same case functions.
syncseg_add_test(tools_stability_cases_test SOURCES tools_stability_cases_test.cpp LIBS syncseg_tools)
# The observer bindings of `syncseg simulate`: schema, --observe, checkpoint places, resume.
syncseg_add_test(tools_observers_test SOURCES tools_observers_test.cpp LIBS syncseg_tools)

# The end-to-end test runs the built program; its path comes through a generated header
# (not a -D flag, which would not match the precompiled Catch2 header's flags).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/syncseg_program.hpp
     CONTENT "#pragma once\n#define SYNCSEG_PROGRAM \"$<TARGET_FILE:syncseg>\"\n#define SYNCSEG_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\"\n")
syncseg_add_test(tools_cli_test SOURCES tools_cli_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: gnuplot missing (cli_workspace.hpp)
target_include_directories(tools_cli_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_cli_test syncseg)
# The ps_analysis subcommands end to end (window, orbit, windows-map, fig3, bench ps).
syncseg_add_test(tools_ps_cli_test SOURCES tools_ps_cli_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: gnuplot missing (cli_workspace.hpp)
target_include_directories(tools_ps_cli_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_ps_cli_test syncseg)
# `syncseg simulate` (the scene reader, and the program end to end: outputs, bad scenes,
# kill -9 and --resume).
syncseg_add_test(tools_simulate_test SOURCES tools_simulate_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: gnuplot missing (cli_workspace.hpp)
target_include_directories(tools_simulate_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_simulate_test syncseg)
# The predicted regions' shading polygons on chosen windows.
syncseg_add_test(tools_regions_test SOURCES tools_regions_test.cpp LIBS syncseg_tools)
# phase-diagram's prediction side on chosen windows, ratios and histories.
syncseg_add_test(tools_phase_diagram_prediction_test SOURCES tools_phase_diagram_prediction_test.cpp LIBS syncseg_tools)
# phase-diagram's expected run cost against the committed paper-size runs' events.
syncseg_add_test(tools_phase_diagram_cost_model_test SOURCES tools_phase_diagram_cost_model_test.cpp LIBS syncseg_tools)
target_include_directories(tools_phase_diagram_cost_model_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# `syncseg phase-diagram` end to end (bad scenes, predicted regions, threads, --resume).
syncseg_add_test(tools_phase_diagram_test SOURCES tools_phase_diagram_test.cpp LIBS syncseg_tools)
target_include_directories(tools_phase_diagram_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_phase_diagram_test syncseg)
# What phase-diagram records of each run: history, time scales, the early stop.
syncseg_add_test(tools_phase_diagram_records_test SOURCES tools_phase_diagram_records_test.cpp LIBS syncseg_tools)
target_include_directories(tools_phase_diagram_records_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_phase_diagram_records_test syncseg)
# Regression: the runs CSV's columns line names every column it has.
syncseg_add_test(tools_regression_runs_columns_described_test SOURCES tools_regression_runs_columns_described_test.cpp
                 LIBS syncseg_tools)
target_include_directories(tools_regression_runs_columns_described_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_regression_runs_columns_described_test syncseg)
# phase-diagram's grid axes of area fraction and H, end to end (against `syncseg window --H`).
syncseg_add_test(tools_phase_diagram_axes_test SOURCES tools_phase_diagram_axes_test.cpp LIBS syncseg_tools)
target_include_directories(tools_phase_diagram_axes_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_phase_diagram_axes_test syncseg)
# The committed paper-size sweep against what its checkpoint gives this build (long).
syncseg_add_test(tools_phase_diagram_reference_test SOURCES tools_phase_diagram_reference_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: gnuplot missing
target_include_directories(tools_phase_diagram_reference_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_phase_diagram_reference_test syncseg)
# The reduced sweep of simulation against the prediction (long: Release CI only).
syncseg_add_test(tools_phase_diagram_regression_test SOURCES tools_phase_diagram_regression_test.cpp LIBS syncseg_tools)
target_include_directories(tools_phase_diagram_regression_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_phase_diagram_regression_test syncseg)
# phase-diagram beyond one process: MPI ranks (skipped, exit 77, without mpirun or MPI), shards and merge.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/distributed_build.hpp
     CONTENT "#pragma once\n#define SYNCSEG_BUILT_WITH_MPI $<BOOL:${SYNCSEG_MPI}>\n")
syncseg_add_test(tools_distributed_test SOURCES tools_distributed_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)
target_include_directories(tools_distributed_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_distributed_test syncseg)
# Issue 16's faults of runs that share a folder, and of signals, end to end (the program).
foreach(name tools_regression_shared_folder_test tools_regression_foreign_checkpoint_test
        tools_regression_stop_signals_test)
  syncseg_add_test(${name} SOURCES ${name}.cpp LIBS syncseg_tools)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_dependencies(${name} syncseg)
endforeach()
syncseg_add_test(tools_regression_signal_during_prediction_test SOURCES tools_regression_signal_during_prediction_test.cpp
                 LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: gnuplot missing (cli_workspace.hpp)
target_include_directories(tools_regression_signal_during_prediction_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_regression_signal_during_prediction_test syncseg)
# The failure path of simulate and phase-diagram: exit 1, nothing written, the checkpoint
# kept and resumed.
syncseg_add_test(tools_failure_path_test SOURCES tools_failure_path_test.cpp LIBS syncseg_tools SKIP_RETURN_CODE 77)  # 77: a case for release builds only
target_include_directories(tools_failure_path_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_failure_path_test syncseg)

# Regression: a PNG cut by a full disk fails the run (a tmpfs in a mount namespace of the
# run's own; skipped, exit 77, where none can be mounted).
syncseg_add_test(tools_regression_full_disk_test SOURCES tools_regression_full_disk_test.cpp LIBS syncseg_tools
                 SKIP_RETURN_CODE 77)
target_include_directories(tools_regression_full_disk_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_regression_full_disk_test syncseg)

# `syncseg report stability` end to end (one cheap case; the cases are tools_stability_cases_test's).
syncseg_add_test(tools_report_cli_test SOURCES tools_report_cli_test.cpp LIBS syncseg_tools)
target_include_directories(tools_report_cli_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_report_cli_test syncseg)

# Regressions of the program end to end (issue 16): one file per fault.
foreach(regression output_name_length unwritable_output orbit_unresolved_amplitude note_before_error
                   flag_number_syntax attractor_probe_count gamma_range_resolved
                   simulate_speed_range segregation_interval unresolved_fall log_axis_range unique_end_orbit)
  set(test tools_regression_${regression}_test)
  syncseg_add_test(${test} SOURCES ${test}.cpp LIBS syncseg_tools)
  target_include_directories(${test} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_dependencies(${test} syncseg)
endforeach()

# The one-way flow between the libraries and between tools' layers, from the #includes.
add_test(NAME tools_layers_test
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_check.cmake)
set_tests_properties(tools_layers_test PROPERTIES LABELS tools)
# `report accuracy`'s measurements: the elastic energy balance, one bead against core, the spread over seeds.
syncseg_add_test(tools_report_accuracy_test SOURCES tools_report_accuracy_test.cpp LIBS syncseg_tools)
target_include_directories(tools_report_accuracy_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tools_report_accuracy_test syncseg)
