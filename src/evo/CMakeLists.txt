# evo: the evolution library (thesis 5.3.2). Knows networks, not simulators.
file(GLOB EVO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo STATIC ${EVO_SOURCES})
target_include_directories(evo PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(evo PUBLIC rtnn_base)
# CMA-ES's linear algebra (src/evo/cmaes.cpp only; no public header needs it).
target_link_libraries(evo PRIVATE Eigen3::Eigen)
