# SPDX-License-Identifier: BSD-3-Clause
# The core libraries' #include lines against their declared dependencies.
#
# Run by ctest as
#   cmake -DLIBRARIES=A,B,... -DA_DIR=<source folder> -DA_DEPENDS=<link libraries, comma-separated> ...
#         -P TestCoreLayers.cmake
# Each library's allowed headers are its own and those of the libraries it
# depends on, directly or through them. The test fails when
# * a file of library A includes (#include "x.h") a header that lives in the
#   folder of a library A does not depend on,
# * a library depends on itself through the others (a cycle),
# * a header name lives in two libraries' folders (which one a file gets would
#   depend on the include order), or a library folder holds no header.
cmake_minimum_required(VERSION 3.16)
string(REPLACE "," ";" libraries "${LIBRARIES}")
set(failures 0)
macro(fail message)
  message(SEND_ERROR "${message}")
  math(EXPR failures "${failures} + 1")
endmacro()

# Direct dependencies on other core libraries; the owner of each header.
foreach (lib IN LISTS libraries)
  string(REPLACE "," ";" deps "${${lib}_DEPENDS}")
  set(direct_${lib})
  foreach (d IN LISTS deps)
    if (d IN_LIST libraries)
      list(APPEND direct_${lib} ${d})
    endif ()
  endforeach ()
  file(GLOB headers RELATIVE "${${lib}_DIR}" "${${lib}_DIR}/*.h" "${${lib}_DIR}/*.inc")
  if (NOT headers)
    fail("${lib}: no header in ${${lib}_DIR}")
  endif ()
  foreach (h IN LISTS headers)
    if (DEFINED owner_${h})
      fail("${h} is in both ${owner_${h}} and ${lib}")
    endif ()
    set(owner_${h} ${lib})
  endforeach ()
endforeach ()

# Transitive closure of the dependencies.
foreach (lib IN LISTS libraries)
  set(closure_${lib})
  set(todo ${direct_${lib}})
  while (todo)
    list(POP_FRONT todo d)
    if (NOT d IN_LIST closure_${lib})
      list(APPEND closure_${lib} ${d})
      list(APPEND todo ${direct_${d}})
    endif ()
  endwhile ()
  if (lib IN_LIST closure_${lib})
    fail("${lib} depends on itself: ${closure_${lib}}")
  endif ()
  message(STATUS "${lib} -> ${direct_${lib}} (all: ${closure_${lib}})")
endforeach ()

# Every quoted #include of every file of every library.
set(checked 0)
foreach (lib IN LISTS libraries)
  file(GLOB files "${${lib}_DIR}/*.h" "${${lib}_DIR}/*.cxx" "${${lib}_DIR}/*.inc")
  foreach (f IN LISTS files)
    file(STRINGS "${f}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach (line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" h "${line}")
      math(EXPR checked "${checked} + 1")
      if (NOT DEFINED owner_${h})
        continue()  # not a core header
      endif ()
      set(o ${owner_${h}})
      if (NOT o STREQUAL lib AND NOT o IN_LIST closure_${lib})
        get_filename_component(name "${f}" NAME)
        fail("${lib}/${name} includes ${h} of ${o}, which ${lib} does not depend on")
      endif ()
    endforeach ()
  endforeach ()
endforeach ()
if (checked LESS 50)
  fail("only ${checked} #include lines found: are the library folders right?")
endif ()
if (failures)
  message(FATAL_ERROR "${failures} layering error(s)")
endif ()
message(STATUS "${checked} #include lines of ${LIBRARIES} respect the layers")
