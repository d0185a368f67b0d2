ftmr_add_test(NAME test_import
  SOURCES px4_params_test.cpp convert_test.cpp sdf_model_test.cpp consistency_test.cpp rotor_drag_import_test.cpp upstream_corpus_test.cpp
          fuzz_regression_test.cpp
  LIBS ftmr::import)
