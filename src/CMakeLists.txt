file(GLOB_RECURSE RCT_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rct/*.cpp)
add_library(rct STATIC ${RCT_LIB_SOURCES} ${RCT_BUILD_STAMP})
add_dependencies(rct rct_build_stamp)
# Position-independent so that the Python module can link it (it changes no result: the checks of
# committed results pass on this build).
set_target_properties(rct PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Schemes and training signals register themselves from static initialisers: consumers link the
# whole archive (RCT_LIB) so that no registration is dropped by the linker.
set(RCT_LIB "$<LINK_LIBRARY:WHOLE_ARCHIVE,rct>" CACHE INTERNAL "")
target_include_directories(rct PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rct
  PUBLIC Eigen3::Eigen rct_warnings
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
          SUNDIALS::arkode_shared
          NLopt::nlopt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads
          urdfdom::urdfdom_model)
target_compile_definitions(rct PRIVATE RCT_VERSION="${PROJECT_VERSION}")

file(GLOB RCT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(rct_cli ${RCT_CLI_SOURCES})
set_target_properties(rct_cli PROPERTIES OUTPUT_NAME rct RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(rct_cli PRIVATE ${RCT_LIB} CLI11::CLI11 tomlplusplus::tomlplusplus)
target_compile_definitions(rct_cli PRIVATE RCT_VERSION="${PROJECT_VERSION}"
                                           RCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The rct Python package (pybind11): the same core, bound (src/python).
if(RCT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
