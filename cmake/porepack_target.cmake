# porepack_target(<target>): per-target C++ standard and warnings; no global flags.
function(porepack_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<BOOL:${POREPACK_WARNINGS_AS_ERRORS}>:-Werror>)
endfunction()
