# Module targets whose include paths enforce the module graph.
#
# ftmr_add_module(NAME <module> SOURCES <files...> [DEPS <targets...>] [PRIVATE_DEPS <targets...>])
#   Static library ftmr_<module>, alias ftmr::<module>. Its only own include directory (PUBLIC)
#   is a per-module include root made at configure time in the build tree:
#     ${FTMR_INCLUDE_ROOTS}/<module>/ftmr/<module> -> include/ftmr/<module>   (symbolic link)
#   so "ftmr/<module>/..." resolves in the module and in whatever links it, and "ftmr/<other>/..."
#   only if ftmr_<other> is reachable through DEPS (linked PUBLIC, hence transitive). Anything
#   else is "No such file or directory". PRIVATE_DEPS (third-party libraries) stay out of the
#   interface; headers in src/<module>/ stay private to the module.
set(FTMR_INCLUDE_ROOTS ${CMAKE_BINARY_DIR}/include_roots)

function(ftmr_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT M_NAME OR NOT M_SOURCES OR M_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "ftmr_add_module(NAME <module> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...]): "
                        "bad arguments '${ARGN}'")
  endif()
  set(headers ${PROJECT_SOURCE_DIR}/include/ftmr/${M_NAME})
  if(NOT IS_DIRECTORY ${headers})
    message(FATAL_ERROR "ftmr_add_module(${M_NAME}): no header folder ${headers}")
  endif()
  set(root ${FTMR_INCLUDE_ROOTS}/${M_NAME})
  file(MAKE_DIRECTORY ${root}/ftmr)
  if(IS_SYMLINK ${root}/ftmr/${M_NAME} OR EXISTS ${root}/ftmr/${M_NAME})
    file(REMOVE ${root}/ftmr/${M_NAME})
  endif()
  file(CREATE_LINK ${headers} ${root}/ftmr/${M_NAME} SYMBOLIC)

  add_library(ftmr_${M_NAME} ${M_SOURCES})
  add_library(ftmr::${M_NAME} ALIAS ftmr_${M_NAME})
  target_include_directories(ftmr_${M_NAME} PUBLIC $<BUILD_INTERFACE:${root}>)
  target_link_libraries(ftmr_${M_NAME} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS} ftmr_warnings)
  target_compile_features(ftmr_${M_NAME} PUBLIC cxx_std_17)
  if(M_NAME IN_LIST FTMR_FUZZ_MODULES)
    target_compile_options(ftmr_${M_NAME} PRIVATE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
  endif()
endfunction()
