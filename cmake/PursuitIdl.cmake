# pursuit_generate_idl(<target> IDL <files...>)
# Runs fastddsgen on each IDL file into the build tree and builds the generated sources as a
# static library <target>. Nothing generated is ever written to the source tree.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(pursuit_generate_idl target)
  cmake_parse_arguments(ARG "" "" "IDL" ${ARGN})
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/generated/pursuit/msg")
  file(MAKE_DIRECTORY "${out_dir}")
  set(sources "")
  foreach(idl IN LISTS ARG_IDL)
    # Every file depends on all of them: they include each other.
    get_filename_component(abs "${idl}" ABSOLUTE)
    get_filename_component(stem "${idl}" NAME_WE)
    set(gen "${out_dir}/${stem}.h" "${out_dir}/${stem}.cxx"
            "${out_dir}/${stem}PubSubTypes.h" "${out_dir}/${stem}PubSubTypes.cxx")
    add_custom_command(
      OUTPUT ${gen}
      COMMAND "${FASTDDSGEN_EXECUTABLE}" -replace -I "${CMAKE_CURRENT_SOURCE_DIR}" -d "${out_dir}" "${abs}"
      DEPENDS ${ARG_IDL}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources ${gen})
  endforeach()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
