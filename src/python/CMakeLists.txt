# The Python package `fapbayes`: the native module _fapbayes (module.cpp,
# convert.cpp and the bind_*.cpp of each area, linking the stages) and the package's Python files, laid out in
# build/python/fapbayes/ so that PYTHONPATH=build/python imports it from
# the build tree; `cmake --install` puts the same package, with the models
# and data it reads by default, into the interpreter's site-packages.
set(package_dir ${PROJECT_BINARY_DIR}/python/fapbayes)
file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)  # module.cpp, convert.cpp and one bind_<area>.cpp per area
pybind11_add_module(fapbayes_python MODULE NO_EXTRAS ${module_sources})
set_target_properties(fapbayes_python PROPERTIES OUTPUT_NAME _fapbayes LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(fapbayes_python PRIVATE fapbayes_lib fapbayes_detect opencv_core opencv_imgproc fapbayes_warnings)
target_include_directories(fapbayes_python SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set(package_files __init__.py __init__.pyi _estimator.py py.typed)
foreach(f ${package_files})
  configure_file(fapbayes/${f} ${package_dir}/${f} COPYONLY)
endforeach()

if(NOT DEFINED FAPBAYES_PYTHON_INSTALL_DIR)
  set(FAPBAYES_PYTHON_INSTALL_DIR ${Python_SITEARCH})
endif()
set(FAPBAYES_PYTHON_INSTALL_DIR ${FAPBAYES_PYTHON_INSTALL_DIR} CACHE PATH "Where cmake --install puts the fapbayes Python package")
install(TARGETS fapbayes_python LIBRARY DESTINATION ${FAPBAYES_PYTHON_INSTALL_DIR}/fapbayes)
install(TARGETS fapbayes_codecs LIBRARY DESTINATION ${FAPBAYES_PYTHON_INSTALL_DIR}/fapbayes/share)
list(TRANSFORM package_files PREPEND fapbayes/)
install(FILES ${package_files} DESTINATION ${FAPBAYES_PYTHON_INSTALL_DIR}/fapbayes)
install(FILES ${PROJECT_SOURCE_DIR}/models/ckplus.json ${PROJECT_SOURCE_DIR}/models/ckplus-mean-neutral.json ${PROJECT_SOURCE_DIR}/models/paper-table2.json
        DESTINATION ${FAPBAYES_PYTHON_INSTALL_DIR}/fapbayes/share/models)
install(FILES ${PROJECT_SOURCE_DIR}/data/neutral-face.csv ${PROJECT_SOURCE_DIR}/data/neutral-face-modes.csv
        DESTINATION ${FAPBAYES_PYTHON_INSTALL_DIR}/fapbayes/share/data)
