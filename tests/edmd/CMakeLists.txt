# tests/edmd: unit tests of syncseg::edmd, one executable per unit, plus regression tests
# for bugs they found. Test cases tagged [long] are the slow statistical ones: leave them
# out under the sanitizers (run those executables with the Catch2 filter "~[long]").
syncseg_add_test(edmd_one_bead_test SOURCES one_bead_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_liftoff_rebase_test SOURCES regression_liftoff_rebase_test.cpp
                 LIBS syncseg::edmd LABELS edmd regression)
syncseg_add_test(edmd_params_test SOURCES params_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_kernels_test SOURCES kernels_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_scheduler_test SOURCES scheduler_test.cpp LIBS syncseg::edmd LABELS edmd)
syncseg_add_test(edmd_regression_touching_pairs_test SOURCES regression_touching_pairs_test.cpp
                 LIBS syncseg::edmd LABELS edmd regression)
