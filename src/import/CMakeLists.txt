# ftmr_import: bring your own vehicle - PX4 control-allocation parameters, Gazebo SDF/URDF models
# and overlays -> ftmr airframes, and the consistency check between two descriptions
# (docs/importers.md). Links core; tinyxml2 and toml++ stay private.
ftmr_add_module(NAME import
  SOURCES
    import_error.cpp
    px4_params.cpp
    overlay.cpp
    sdf_model.cpp
    convert.cpp
    consistency.cpp
  DEPS ftmr::core
  PRIVATE_DEPS tinyxml2::tinyxml2 tomlplusplus::tomlplusplus)
