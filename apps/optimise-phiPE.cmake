# optimise-phiPE: optimal phi_PE (Remark 4), ASMP horizon, PSMP amplitude (Remark 5).
add_executable(optimise-phiPE ${CMAKE_CURRENT_SOURCE_DIR}/optimise-phiPE.cpp)
target_link_libraries(optimise-phiPE PRIVATE ftmr::io ftmr::optim
  ftmr_warnings)
target_compile_definitions(optimise-phiPE PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
