# Replace CMake's per-configuration flags so that no configuration defines
# NDEBUG (Debian's Simbody is built without it; see MODEL.md §6).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  set(CMAKE_CXX_FLAGS_${cfg} "-O2" CACHE STRING "No -DNDEBUG: Simbody State layout" FORCE)
  # C too: the controller plugins the tests build (tests/plugins) are C.
  set(CMAKE_C_FLAGS_${cfg} "-O2" CACHE STRING "No -DNDEBUG" FORCE)
endforeach()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "No -DNDEBUG" FORCE)
set(CMAKE_CXX_FLAGS_DEBUG "-O0 -g" CACHE STRING "Debug" FORCE)
