# Include views: the include directory of a library is not the repository root but a folder in the
# build tree holding links to exactly the source folders its layer may include (docs/architecture.md,
# "Layers"). An include across a forbidden line then fails to compile, as it fails
# scripts/check-layers. Only the top (apps/, tests/, bench/, fuzz/) sees the whole root.
#
#   utexgen_include_view(TARGET PUBLIC|PRIVATE|INTERFACE FOLDER...)
#
# FOLDERs are relative to the repository root (core, graph, nodes/common, ...); none may lie
# inside another one of the same view.
function(utexgen_include_view target scope)
  set(view ${CMAKE_BINARY_DIR}/include_views/${target})
  set(record ${view}.folders)
  # Links of an earlier configure that are no longer wanted go (file(REMOVE) removes a link
  # itself, never what it points to).
  if(EXISTS ${record})
    file(STRINGS ${record} previous)
    foreach(folder IN LISTS previous)
      if(NOT folder IN_LIST ARGN AND IS_SYMLINK ${view}/${folder})
        file(REMOVE ${view}/${folder})
      endif()
    endforeach()
  endif()
  foreach(folder IN LISTS ARGN)
    if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${folder})
      message(FATAL_ERROR "utexgen_include_view(${target}): no folder '${folder}' in the repository")
    endif()
    if(NOT IS_SYMLINK ${view}/${folder})
      get_filename_component(parent ${view}/${folder} DIRECTORY)
      file(MAKE_DIRECTORY ${parent})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${view}/${folder} SYMBOLIC)
    endif()
  endforeach()
  string(REPLACE ";" "\n" lines "${ARGN}")
  file(WRITE ${record} "${lines}\n")
  target_include_directories(${target} ${scope} ${view})
endfunction()
