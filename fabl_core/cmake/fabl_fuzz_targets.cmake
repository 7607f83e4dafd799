# fabl_fuzz_targets(<link_target> <name>...): one libFuzzer executable fuzz_<name> from fuzz/fuzz_<name>.cpp
# per name, linked to <link_target>, installed in lib/<project>/fuzz (scripts/fuzz.sh runs them). clang
# only; the sanitizers and fuzzer coverage of the code under test come from scripts/build_sanitized.sh.
function(fabl_fuzz_targets link_target)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FABL_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  foreach(name ${ARGN})
    add_executable(fuzz_${name} fuzz/fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${link_target})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    install(TARGETS fuzz_${name} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/${PROJECT_NAME}/fuzz)
  endforeach()
endfunction()
