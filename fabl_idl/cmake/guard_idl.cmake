# Wraps an IDL file in an include guard: rosidl's IDL files have none, and fastddsgen's preprocessor
# rejects a type defined twice when two messages include the same dependency.
# Usage: cmake -DIN=<idl> -DOUT=<idl> -DGUARD=<macro> -P guard_idl.cmake
file(READ "${IN}" body)
file(WRITE "${OUT}" "#ifndef ${GUARD}\n#define ${GUARD}\n${body}\n#endif  // ${GUARD}\n")
