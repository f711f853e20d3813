# Finds fuzzylite 6 (Debian: libfuzzylite-dev for the library, fuzzylite for the command).
# Defines Fuzzylite_FOUND, the imported target Fuzzylite::fuzzylite and Fuzzylite_EXECUTABLE.
find_path(Fuzzylite_INCLUDE_DIR NAMES fl/Headers.h)
find_library(Fuzzylite_LIBRARY NAMES fuzzylite)
find_program(Fuzzylite_EXECUTABLE NAMES fuzzylite)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Fuzzylite REQUIRED_VARS Fuzzylite_LIBRARY Fuzzylite_INCLUDE_DIR)
if(Fuzzylite_FOUND AND NOT TARGET Fuzzylite::fuzzylite)
  add_library(Fuzzylite::fuzzylite UNKNOWN IMPORTED)
  set_target_properties(Fuzzylite::fuzzylite PROPERTIES IMPORTED_LOCATION "${Fuzzylite_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${Fuzzylite_INCLUDE_DIR}")
endif()
mark_as_advanced(Fuzzylite_INCLUDE_DIR Fuzzylite_LIBRARY Fuzzylite_EXECUTABLE)
