# The Python module: build/<preset>/python/rct (the package, with the _rct extension beside it),
# importable with PYTHONPATH=build/<preset>/python; `cmake --install` puts it in
# <prefix>/lib/python3.X/dist-packages/rct (Debian's path for a local install).
# NO_EXTRAS: no link-time optimisation (its serial-LTRANS notes would break the zero-warning build).
pybind11_add_module(rct_python MODULE NO_EXTRAS rct_module.cpp py_compensator.cpp)
set(RCT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/rct CACHE INTERNAL "")
set_target_properties(rct_python PROPERTIES OUTPUT_NAME _rct LIBRARY_OUTPUT_DIRECTORY ${RCT_PYTHON_DIR})
target_link_libraries(rct_python PRIVATE ${RCT_LIB} tomlplusplus::tomlplusplus)
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(rct/${file} ${RCT_PYTHON_DIR}/${file} COPYONLY)
endforeach()
set(RCT_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/rct
    CACHE STRING "where cmake --install puts the rct Python package (under the prefix)")
install(TARGETS rct_python LIBRARY DESTINATION ${RCT_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES rct/__init__.py rct/__init__.pyi rct/py.typed DESTINATION ${RCT_PYTHON_INSTALL_DIR}
        COMPONENT python)
