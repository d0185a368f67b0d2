# ftmr_io: everything between the library and a user: atomic file writes, checked stdout,
# escaping for gnuplot/CSV/XML, SVG plots through gnuplot without a shell, the CLI edge
# (exit codes, parsing, 1-based rotor numbers), and the JSON/CSV/text form of every report.
# It sits above every other module. nlohmann_json is private (reports leave as text); CLI11 is
# public (header-only, used by the apps).
ftmr_add_module(NAME io
  SOURCES
    output.cpp
    interrupt.cpp
    escape.cpp
    gnuplot.cpp
    cli.cpp
    tilt_design_io.cpp
    airframe_report_io.cpp
    failed_quad_study_io.cpp
    scenario_io.cpp
    scenario_cli.cpp
    hover_after_failure_io.cpp
    import_io.cpp
    html_report.cpp
    envelope_io.cpp
    envelope_cli.cpp
    import_cli.cpp
    shard_io.cpp
    scenario_shard_io.cpp
    timings.cpp
  DEPS ftmr::analysis ftmr::optim ftmr::equilibrium ftmr::scenario ftmr::import CLI11::CLI11
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
