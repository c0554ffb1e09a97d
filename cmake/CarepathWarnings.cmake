# Warning flags as an INTERFACE target linked privately into every carepath target.
# -Werror only when carepath is the top-level project (CAREPATH_WERROR), so consumers never break.
add_library(carepath_warnings INTERFACE)
target_compile_options(carepath_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${CAREPATH_WERROR}>>:-Werror>)
