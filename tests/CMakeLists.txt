# One folder per library folder; one test file per module.
foreach(dir base mesh io plex apps install fuzz geometry operators adapt layers coupling)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
