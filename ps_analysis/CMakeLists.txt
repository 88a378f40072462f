# ps_analysis: period-1 orbits, the Jacobian D, multipliers and PS windows.
add_library(syncseg_ps_analysis
  src/orbit_equations.cpp
  src/jacobian.cpp
  src/orbit_solver.cpp
  src/windows.cpp
  src/closed_forms.cpp
  src/basin.cpp
  src/window_map.cpp
  src/phase_histogram.cpp
  src/precise_reference.cpp)
add_library(syncseg::ps_analysis ALIAS syncseg_ps_analysis)
set_target_properties(syncseg_ps_analysis PROPERTIES EXPORT_NAME ps_analysis OUTPUT_NAME syncseg_ps_analysis
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(syncseg_ps_analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(syncseg_ps_analysis
  PUBLIC syncseg::core Eigen3::Eigen
  PRIVATE GSL::gsl $<BUILD_INTERFACE:syncseg_build_flags>)

install(TARGETS syncseg_ps_analysis EXPORT syncsegTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
