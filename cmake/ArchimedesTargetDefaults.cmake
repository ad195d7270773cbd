# Settings every Archimedes target shares, applied per target (never globally).
function(archimedes_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF
                                             POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor)
  if(ARCHIMEDES_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ARCHIMEDES_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(ARCHIMEDES_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  elseif(ARCHIMEDES_X86_64_V2)
    target_compile_options(${target} PRIVATE -march=x86-64-v2)
  endif()
endfunction()
