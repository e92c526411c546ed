# Warnings as an INTERFACE target: linked PRIVATE by our own targets only, never global flags.
add_library(pursuit_warnings INTERFACE)
add_library(pursuit::warnings ALIAS pursuit_warnings)
target_compile_options(pursuit_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual>)
# (-Wnull-dereference is left out: GCC 12 raises it inside CLI11 and libstdc++ inlines.)
