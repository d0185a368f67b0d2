ftmr_add_test(NAME test_io
  SOURCES
    output_test.cpp
    escape_test.cpp
    gnuplot_test.cpp
    cli_test.cpp
    scenario_io_test.cpp
    scenario_cli_test.cpp
    html_report_test.cpp
    shard_io_test.cpp
  LIBS ftmr::io tinyxml2::tinyxml2)
