# fabl_idl_cyclone_types(<sources_var> <include_dir> <message>...): C types for Eclipse Cyclone DDS, made by
# its idlc from fabl_idl's IDL (e.g. rmw_dds_common/msg/Gid), for tests that talk to this workspace from a
# second DDS vendor. Sets <sources_var> to the generated .c files; their headers are under <include_dir>.
# No type information (-t), so that matching is by ROS 2's type name, as with Fast DDS.
function(fabl_idl_cyclone_types sources_var include_dir)
  find_program(FABL_CYCLONE_IDLC idlc REQUIRED)   # Debian: cyclonedds-tools
  set(sources "")
  foreach(idl ${ARGN})
    get_filename_component(dir ${idl} DIRECTORY)
    add_custom_command(OUTPUT ${include_dir}/${idl}.c ${include_dir}/${idl}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${include_dir}/${dir}
      COMMAND ${FABL_CYCLONE_IDLC} -t -W no-implicit-extensibility -I ${fabl_idl_IDL_DIR} -o ${include_dir}/${dir}
        ${fabl_idl_IDL_DIR}/${idl}.idl
      DEPENDS ${fabl_idl_IDL_DIR}/${idl}.idl
      COMMENT "idlc ${idl}.idl"
      VERBATIM)
    list(APPEND sources ${include_dir}/${idl}.c)
  endforeach()
  set(${sources_var} ${sources} PARENT_SCOPE)
endfunction()
