# The README's C++ snippets, each generated into a source file as the body of a function and
# compiled by the build: a snippet that stops compiling fails the build. An HTML comment
# "<!-- snippet inputs: PARAMETERS -->" just before a snippet gives the function's parameters
# (the images or unions the snippet takes); its #include lines go to the top of the file.
set(readmeFile ${UnionOfSpheres_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readmeFile})
include(${CMAKE_CURRENT_LIST_DIR}/ReadmeBlocks.cmake)
file(READ ${readmeFile} rest)
set(snippetSources "")
set(number 0)
while(TRUE)
  readme_next_block("${rest}" cpp "" found code before rest)
  if(NOT found)
    break()
  endif()
  set(parameters "")
  if(before MATCHES "<!-- snippet inputs: ([^\n]*) -->\n$")
    set(parameters "${CMAKE_MATCH_1}")
  endif()
  string(REGEX MATCHALL "#include [^\n]*" includes "${code}")
  string(REPLACE ";" "\n" includes "${includes}")
  string(REGEX REPLACE "#include [^\n]*\n" "" body "${code}")
  math(EXPR number "${number} + 1")
  set(source ${CMAKE_CURRENT_BINARY_DIR}/ReadmeSnippets/ReadmeSnippet${number}.cxx)
  file(CONFIGURE OUTPUT ${source} CONTENT "// Generated from README.md (C++ snippet ${number}); edit the README.
${includes}

void
ReadmeSnippet${number}(${parameters})
{
${body}}
" @ONLY)
  list(APPEND snippetSources ${source})
endwhile()
if(number LESS 7)
  message(FATAL_ERROR "README.md: found ${number} C++ snippets, expected at least 7")
endif()
add_library(UnionOfSpheresReadmeSnippets OBJECT ${snippetSources})
target_link_libraries(UnionOfSpheresReadmeSnippets PRIVATE ${UnionOfSpheresTestLibraries})
