# zerog_warnings(target): the project's warning set, PRIVATE to each target.
function(zerog_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(ZEROG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
