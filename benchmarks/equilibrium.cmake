# bm_equilibrium: hover after failure (all single failures of a hexacopter and a quadrotor, the
# hexacopter's pairs, the coaxial octocopter's singles and pairs, one exact LP at fixed tilt and yaw rate).
ftmr_add_benchmark(NAME bm_equilibrium SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_equilibrium.cpp LIBS ftmr::equilibrium)
