# Parameter blocks and scene registration (cases/driver/parameter_block.h, scene.h).
# ParameterBlock's GoogleTest: its own executable, as it needs deal.II (the unit tests link
# cairn_dem only).
add_executable(cairn_driver_tests ${CMAKE_CURRENT_SOURCE_DIR}/driver/test_parameter_block.cc
                                  ${CMAKE_SOURCE_DIR}/cases/driver/parameter_block.cc)
target_link_libraries(cairn_driver_tests GTest::gtest GTest::gtest_main cairn_warnings)
target_include_directories(cairn_driver_tests PRIVATE ${CMAKE_SOURCE_DIR})
DEAL_II_SETUP_TARGET(cairn_driver_tests)
add_test(NAME unit_driver_parameter_block COMMAND cairn_driver_tests)
# Every scene file's registration reaches the program (none dropped by the linker).
add_test(NAME scenes.registered
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/driver/check_scene_registry.py
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/scenes)
