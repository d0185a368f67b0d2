# ftmr_core: conventions, State, 2-D geometry, airframe model, TOML loader, effectiveness matrices,
# report. Eigen is the only public dependency; toml++ is private to the loader.
ftmr_add_module(NAME core
  SOURCES
    airframe.cpp
    airframe_io.cpp
    airframe_format.cpp
    effectiveness.cpp
    report.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
