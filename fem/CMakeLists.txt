# cairn_fem: the deal.II plane-strain elastic far field (one translation unit,
# explicit instantiation for dim = 2).
add_library(cairn_fem elastic_far_field.cc)
DEAL_II_SETUP_TARGET(cairn_fem)
# Consumers include "fem/elastic_far_field.h" and need deal.II's headers.
target_include_directories(cairn_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(cairn_fem SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
# DEAL_II_SETUP_TARGET uses the plain target_link_libraries signature.
target_link_libraries(cairn_fem cairn_warnings)
