# CMake helpers shared by the hf C++ packages (exported through hf_param_check's CFG_EXTRAS: a package that
# find_package(catkin COMPONENTS hf_param_check ...) has them).

# hf_add_gtest(TARGET SOURCES... [LIBRARIES libs...])
#   catkin_add_gtest + target_link_libraries (skipped like catkin_add_gtest when gtest is missing).
function(hf_add_gtest target)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  catkin_add_gtest(${target} ${ARG_UNPARSED_ARGUMENTS})
  if(TARGET ${target} AND ARG_LIBRARIES)
    target_link_libraries(${target} ${ARG_LIBRARIES})
  endif()
endfunction()

# hf_add_pybind11_module(TARGET SOURCE [LIBRARIES libs...])
#   A pybind11 module importable as `from <package> import TARGET` from the devel space and the install space
#   (needs find_package(pybind11) first); installs it too.
function(hf_add_pybind11_module target source)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  pybind11_add_module(${target} MODULE ${source})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
  install(TARGETS ${target} LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
endfunction()
