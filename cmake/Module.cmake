# a4d_module(<name> SOURCES <file>... [PUBLIC <dep>...] [PRIVATE <dep>...] [COMPONENTS <module>...])
# One library per module: attention4d_<name>, aliased and exported as attention4d::<name>,
# headers under <folder>/include/attention4d/<name>/, installed with the package as a component
# of its own (its targets in attention4d-<name>-targets.cmake). COMPONENTS names the modules it
# links, so that find_package(attention4d COMPONENTS <name>) loads those and no others.
function(a4d_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE;COMPONENTS" ${ARGN})
  set(target attention4d_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(attention4d::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set(components "")
  foreach(component IN LISTS ARG_COMPONENTS)
    list(APPEND components attention4d::${component})
  endforeach()
  target_link_libraries(${target} PUBLIC ${components} ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_features(${target} PUBLIC cxx_std_20)
  install(TARGETS ${target} EXPORT attention4d-${name}-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT attention4d-${name}-targets NAMESPACE attention4d:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/attention4d)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # What the package's config file needs to know: the modules this one links.
  set_property(GLOBAL APPEND PROPERTY A4D_COMPONENTS ${name})
  set_property(GLOBAL PROPERTY A4D_COMPONENT_${name}_NEEDS "${ARG_COMPONENTS}")
endfunction()
