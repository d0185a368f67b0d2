# libFuzzer targets (clang only), built inside the sanitizer tree of the project when it is
# configured with -DFTMR_FUZZ=ON (top-level CMakeLists.txt): every library source there is
# compiled once with ASan + UBSan, the parser modules (FTMR_FUZZ_MODULES: core, io, import,
# scenario) also with libFuzzer coverage instrumentation (-fsanitize=fuzzer-no-link), and the
# targets below add libFuzzer's main. scripts/fuzz.sh configures, builds and runs them:
#   cmake -S . -B build-san -DCMAKE_CXX_COMPILER=clang++ -DFTMR_SANITIZE=ON -DFTMR_FUZZ=ON
# The seed corpora live in corpus/<target>/, crash inputs found are kept in regressions/<target>/
# and replayed in every ordinary test run by tests/core/fuzz_regression_test.cpp (airframe),
# tests/io/cli_test.cpp (rotor_list), tests/import/fuzz_regression_test.cpp (px4, sdf) and
# tests/scenario/fuzz_regression_test.cpp (scenario) and tests/io/scenario_cli_test.cpp
# (scenario_cli: the command line of simulate-scenario, one argument per line) and
# tests/io/shard_io_test.cpp (shard: a shard file as ftmr-merge reads it).
foreach(pair "airframe;ftmr::core" "rotor_list;ftmr::io" "px4;ftmr::import" "sdf;ftmr::import"
             "scenario;ftmr::scenario" "scenario_cli;ftmr::io" "shard;ftmr::io")
  list(GET pair 0 t)
  list(GET pair 1 lib)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${lib} ftmr_warnings)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_scenario_cli PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
