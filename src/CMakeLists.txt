# ---- core: Eigen only in the public interface; toml++ private to the loader.
add_library(ftmr_core
  core/airframe.cpp
  core/airframe_io.cpp
  core/effectiveness.cpp
  core/report.cpp
)
add_library(ftmr::core ALIAS ftmr_core)
target_include_directories(ftmr_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ftmr_core PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus ftmr_warnings)
target_compile_features(ftmr_core PUBLIC cxx_std_17)

# Each further module owns a CMakeLists.txt in its folder listing its sources: Eigen-only modules
# (sim, planner, control) add them to ftmr_core; the others are their own targets.
foreach(mod sim planner control analysis optim equilibrium pathplan scenario io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
