# ftmr-html-report: one self-contained HTML report of a results folder (README command 1).
add_executable(ftmr-html-report ${CMAKE_CURRENT_SOURCE_DIR}/ftmr-html-report.cpp)
target_link_libraries(ftmr-html-report PRIVATE ftmr::io ftmr_warnings)
