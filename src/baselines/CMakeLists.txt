# ftmr_baselines: comparison baselines of the paper, on top of the planner's fault model: the
# reference governor of Nam et al. Section 5.3 (their ref. [26]). NLopt is private: no solver
# header appears in include/ftmr/baselines.
add_library(ftmr_baselines reference_governor.cpp)
add_library(ftmr::baselines ALIAS ftmr_baselines)
target_link_libraries(ftmr_baselines PUBLIC ftmr::planner PRIVATE NLopt::nlopt ftmr_warnings)
target_compile_features(ftmr_baselines PUBLIC cxx_std_17)
