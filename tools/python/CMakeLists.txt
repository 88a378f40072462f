# The `syncseg` Python module: the libraries' own options and results (ps windows, orbits,
# maps, one-bead runs, the many-bead Simulation and a simulate scene's observers) as Python
# calls with numpy arrays. A compiled extension, syncseg._syncseg (pybind11), wrapped by the
# small pure-Python package syncseg/ (docstrings, type stubs, py.typed).
#
# Importable from the build tree with PYTHONPATH=<build>/tools/python; `cmake --install`
# puts the package in the interpreter's site-packages under the install prefix.

# Debian's python3-numpy and python3-pytest are for Debian's interpreter: prefer it to one
# earlier on PATH (a pyenv shim) that has neither.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "syncseg Python module: off (needs the Debian packages python3-dev, python3-numpy, pybind11-dev)")
  return()
endif()
message(STATUS "syncseg Python module: on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

pybind11_add_module(syncseg_python MODULE NO_EXTRAS  # no LTO: the link stays seconds (the CI budget), the glue is thin
  src/module.cpp      # errors, signals, the module's assembly
  src/ps.cpp          # window, orbit, window_map, closed_forms
  src/bounce.cpp      # bounce: core's one-bead ensemble
  src/simulation.cpp  # load_scene, Simulation, observers, checkpoints
  src/bench.cpp)      # the C++ side of `syncseg bench python`
set_target_properties(syncseg_python PROPERTIES
  OUTPUT_NAME _syncseg
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/syncseg)
target_compile_features(syncseg_python PRIVATE cxx_std_20)
target_link_libraries(syncseg_python PRIVATE syncseg_tools Python3::NumPy $<BUILD_INTERFACE:syncseg_build_flags>)
# syncseg_tools is a static library: its code goes into the shared extension.
set_target_properties(syncseg_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib syncseg_core syncseg_ps_analysis syncseg_edmd)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

# The pure-Python part beside the extension, so the build tree's folder is the package.
set(syncseg_python_files syncseg/__init__.py syncseg/_syncseg.pyi syncseg/py.typed)
foreach(file IN LISTS syncseg_python_files)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the install prefix: the interpreter's
# own site-packages for this prefix (Debian: lib/python3.11/dist-packages under /usr/local, on
# python3's path), so that a --prefix elsewhere (tests/consumer's) keeps it inside the prefix.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE syncseg_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${syncseg_platlib}" NORMALIZE syncseg_platlib_in_prefix)
if(syncseg_platlib_in_prefix)
  cmake_path(RELATIVE_PATH syncseg_platlib BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX} OUTPUT_VARIABLE syncseg_site)
else()
  set(syncseg_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(SYNCSEG_PYTHON_INSTALL_DIR "${syncseg_site}" CACHE STRING
    "where cmake --install puts the syncseg Python package, relative to the install prefix")
install(TARGETS syncseg_python LIBRARY DESTINATION ${SYNCSEG_PYTHON_INSTALL_DIR}/syncseg)
install(FILES ${syncseg_python_files} DESTINATION ${SYNCSEG_PYTHON_INSTALL_DIR}/syncseg)
# `syncseg bench python` runs this interpreter on the build tree's package by default.
set_source_files_properties(${PROJECT_SOURCE_DIR}/tools/src/commands/bench/python.cpp
  DIRECTORY ${PROJECT_SOURCE_DIR}/tools
  PROPERTIES COMPILE_DEFINITIONS
    "SYNCSEG_PYTHON_EXECUTABLE=\"${Python3_EXECUTABLE}\";SYNCSEG_PYTHON_MODULE_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\"")
# For the tests (tests/python/): the interpreter the module is built for.
set(SYNCSEG_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
set(SYNCSEG_PYTHON_INSTALLED_AT ${CMAKE_INSTALL_PREFIX}/${SYNCSEG_PYTHON_INSTALL_DIR} CACHE INTERNAL "")
