# One static library per layer folder (docs/architecture.md). A layer sees the
# headers of its own folder and of the layers it DEPENDS on, nothing else: its
# include root ${CMAKE_BINARY_DIR}/layers/<name> holds one link, <name> ->
# the folder, and the roots of the layers below reach it only through
# target_link_libraries. An #include that climbs a layer therefore fails to
# compile ("No such file or directory"); tests/build checks both the graph of
# the sources' includes and that such an include is refused.
#
#   amt_add_layer(<name> [DEPENDS <layer>...] [PUBLIC_LIBS <lib>...] [PRIVATE_LIBS <lib>...]
#                 [EXCLUDE <file>...])
#
# defines the target amt_<name> (alias amt::<name>) from <folder>/*.cpp but the EXCLUDE ones.
# apps/ and fmu/ (the FMU, docs/fmu.md) are top folders defined the same way: no layer
# DEPENDS on them, so the include-graph test refuses any include of theirs from below.
function(amt_add_layer name)
  cmake_parse_arguments(L "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS;EXCLUDE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(x ${L_EXCLUDE})
    list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/${x})
  endforeach()
  set(target amt_${name})
  add_library(${target} STATIC ${srcs})
  add_library(amt::${name} ALIAS ${target})
  amt_layer_root(${name} ${target} DEPENDS ${L_DEPENDS})
  set(deps)
  foreach(d ${L_DEPENDS})
    list(APPEND deps amt_${d})
  endforeach()
  target_link_libraries(${target} PUBLIC ${deps} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

# A top folder on the layering that is not a layer library (python/: a module that links the
# layers into a shared object) joins it with amt_layer_root(<name> <target> DEPENDS <layer>...):
# <target> gets the folder's include root, and tests/build checks the folder's includes.
function(amt_layer_root name target)
  cmake_parse_arguments(L "" "" "DEPENDS" ${ARGN})
  set(root ${CMAKE_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
  set_property(GLOBAL APPEND PROPERTY AMT_LAYERS ${name})
  set_property(GLOBAL PROPERTY AMT_LAYER_DEPENDS_${name} "${L_DEPENDS}")
  set_property(GLOBAL PROPERTY AMT_LAYER_ROOT_${name} "${root}")
endfunction()
