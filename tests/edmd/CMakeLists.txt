# tests/edmd: unit tests of syncseg::edmd, one executable per unit, plus regression tests
# for the bugs they found (regression_*). The slow statistical cases (the paper's Fig. 4
# and Fig. 6 over five seeds, ~50 s in Release) are tagged [long] and their executable is labelled
# "long", so that the sanitizer run (ctest -LE long) leaves them out.
# (One label per test: syncseg_add_test passes a list of labels on badly.)
syncseg_add_test(edmd_params_test SOURCES params_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_serialize_test SOURCES serialize_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_kernels_test SOURCES kernels_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_cells_test SOURCES cells_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_scheduler_test SOURCES scheduler_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_simulation_test SOURCES simulation_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_checkpoint_test SOURCES checkpoint_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_invariants_test SOURCES invariants_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_one_bead_test SOURCES one_bead_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_elastic_test SOURCES elastic_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_segregation_test SOURCES segregation_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_collision_angles_test SOURCES collision_angles_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_plate_phases_test SOURCES plate_phases_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_time_scales_test SOURCES time_scales_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_trajectory_revision_test SOURCES trajectory_revision_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_snapshots_test SOURCES snapshots_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_statistical_test SOURCES statistical_test.cpp LIBS syncseg::edmd LABELS long)
syncseg_add_test(edmd_regression_liftoff_rebase_test SOURCES regression_liftoff_rebase_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_touching_pairs_test SOURCES regression_touching_pairs_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_pressed_on_riding_test SOURCES regression_pressed_on_riding_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_checkpoint_sizes_test SOURCES regression_checkpoint_sizes_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_thin_gap_test SOURCES regression_thin_gap_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_small_box_test SOURCES regression_small_box_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_huge_box_test SOURCES regression_huge_box_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_sample_times_test SOURCES regression_sample_times_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_unresolved_amplitude_test SOURCES regression_unresolved_amplitude_test.cpp
                 LIBS syncseg::edmd LABELS edmd)
