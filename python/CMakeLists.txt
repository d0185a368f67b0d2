# The Python module ftmr: python/ftmr/*.py (the package) and the pybind11 extension
# ftmr._ftmr (python/src/module.cpp), both placed in ${CMAKE_BINARY_DIR}/python/ftmr so that
# PYTHONPATH=<build>/python makes `import ftmr` work (docs/python.md). Debian's interpreter
# (/usr/bin/python3) is the one the Debian pybind11 / numpy packages serve.
set(PYBIND11_FINDPYTHON OFF)
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the ftmr module (Debian's)")
find_package(pybind11 2.6 REQUIRED CONFIG)

set(FTMR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# NO_EXTRAS: no link-time optimisation or stripping (the libraries are ordinary objects; the
# sanitizer tree needs plain clang links).
pybind11_add_module(ftmr_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(ftmr_python PROPERTIES OUTPUT_NAME _ftmr LIBRARY_OUTPUT_DIRECTORY ${FTMR_PYTHON_DIR}/ftmr)
target_link_libraries(ftmr_python PRIVATE ftmr::io ftmr::import ftmr::equilibrium ftmr::analysis ftmr::optim
                                          ftmr::scenario ftmr::core tomlplusplus::tomlplusplus ftmr_warnings)
target_compile_definitions(ftmr_python PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")

# The pure-Python part of the package, copied next to the extension on every build.
file(GLOB FTMR_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ftmr/*.py)
set(_copied)
foreach(f ${FTMR_PY_SOURCES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${FTMR_PYTHON_DIR}/ftmr/${n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                     ${FTMR_PYTHON_DIR}/ftmr/${n} DEPENDS ${f} COMMENT "ftmr python: ${n}")
  list(APPEND _copied ${FTMR_PYTHON_DIR}/ftmr/${n})
endforeach()
add_custom_target(ftmr_python_files ALL DEPENDS ${_copied})
add_dependencies(ftmr_python ftmr_python_files)

# The pytest suite (python/tests), one ctest test: it imports the module from this tree and
# compares with the CLIs of this tree (apps/). Debian's python3-pytest. In a sanitizer tree
# (FTMR_SANITIZE) the module is ASan-instrumented while /usr/bin/python3 is not, so the ASan
# runtime is preloaded (clang's shared runtime, which also holds UBSan's) and leak detection is off
# (CPython does not free everything at exit); the CLIs the tests start run without the preload
# (their runtime is linked in). docs/python.md says why the suite runs in that tree.
if(FTMR_BUILD_TESTS)
  set(_py_env "PYTHONPATH=${FTMR_PYTHON_DIR}" "FTMR_APPS_DIR=${CMAKE_BINARY_DIR}/apps"
              "FTMR_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
  if(FTMR_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE _asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT EXISTS "${_asan_rt}")
      message(FATAL_ERROR "FTMR_PYTHON with FTMR_SANITIZE: needs clang's shared ASan runtime, got '${_asan_rt}'")
    endif()
    list(APPEND _py_env "LD_PRELOAD=${_asan_rt}" "FTMR_SANITIZED=1"
                        "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
                        "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
  add_test(NAME python_pytest
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${_py_env}" LABELS python)
endif()
