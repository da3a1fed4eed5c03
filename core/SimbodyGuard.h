/** @file
Single include point for Simbody. Debian's Simbody 3.7 is built without NDEBUG
and SimTK::State has a different layout with it, which crashes in
realizeTopology (MODEL.md §6). Every translation unit of the project that uses
Simbody includes this header instead of <Simbody.h>, so a leaked -DNDEBUG is a
compile error rather than a mysterious crash. */
#pragma once

#if defined(NDEBUG)
#error \
    "amtsim: NDEBUG is defined, but Debian's Simbody is built without it (SimTK::State layout differs). Build with -O2 and no -DNDEBUG."
#endif

#include <Simbody.h>
