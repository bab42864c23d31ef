# The README's C++ snippets, each generated into a source file as the body of a function and
# compiled by the build: a snippet that stops compiling fails the build. An HTML comment
# "<!-- snippet inputs: PARAMETERS -->" just before a snippet gives the function's parameters
# (the images or unions the snippet takes); its #include lines go to the top of the file.
set(readmeFile ${UnionOfSpheres_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readmeFile})
file(READ ${readmeFile} rest)
set(fence "```")
set(snippetSources "")
set(number 0)
while(TRUE)
  string(FIND "${rest}" "${fence}cpp\n" start)
  if(start EQUAL -1)
    break()
  endif()
  string(SUBSTRING "${rest}" 0 ${start} before)
  set(parameters "")
  if(before MATCHES "<!-- snippet inputs: ([^\n]*) -->\n$")
    set(parameters "${CMAKE_MATCH_1}")
  endif()
  math(EXPR codeStart "${start} + 7")
  string(SUBSTRING "${rest}" ${codeStart} -1 rest)
  string(FIND "${rest}" "${fence}" end)
  string(SUBSTRING "${rest}" 0 ${end} code)
  string(SUBSTRING "${rest}" ${end} -1 rest)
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
target_link_libraries(UnionOfSpheresReadmeSnippets PRIVATE UnionOfSpheres ${ITK_LIBRARIES})
