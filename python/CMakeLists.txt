# The Python module `import uchosma` (docs/python.md): the package uchosma/ (pure Python, the
# functions and their documentation) over the extension uchosma._uchosma (src/module.cpp, built
# with pybind11 against uchosma::tune and uchosma::verify). The build tree holds an importable
# copy of the package in ${CMAKE_CURRENT_BINARY_DIR} (the tests put it on PYTHONPATH);
# `cmake --install` copies it into the interpreter's site/dist-packages under the prefix
# (UCHOSMA_PYTHON_INSTALL_DIR, relative to it).
pybind11_add_module(uchosma_python MODULE src/module.cpp)
set_target_properties(uchosma_python PROPERTIES OUTPUT_NAME _uchosma
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/uchosma)
target_link_libraries(uchosma_python PRIVATE uchosma_tuner_lib uchosma_verify_lib tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json uchosma_warnings)

file(GLOB _uchosma_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uchosma/*.py)
foreach(f IN LISTS _uchosma_py)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/uchosma/${name} COPYONLY)
endforeach()

# Where the interpreter looks for packages, relative to its data prefix: on Debian
# lib/python3.X/dist-packages (under /usr/local, the default prefix, it imports from there),
# elsewhere lib/python3.X/site-packages.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
  OUTPUT_VARIABLE _uchosma_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(UCHOSMA_PYTHON_INSTALL_DIR ${_uchosma_site} CACHE STRING
    "Where `cmake --install` puts the Python package uchosma, relative to the prefix")
install(TARGETS uchosma_python LIBRARY DESTINATION ${UCHOSMA_PYTHON_INSTALL_DIR}/uchosma)
install(FILES ${_uchosma_py} DESTINATION ${UCHOSMA_PYTHON_INSTALL_DIR}/uchosma)
