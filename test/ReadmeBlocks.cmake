# Markdown code blocks, for the checks that compile and build the README's snippets.

# Finds the first code block of `text` fenced as `language` (cpp, cmake) whose code starts with
# `prefix` (may be empty). Sets `found` to TRUE or FALSE, and when found `code` to its code,
# `before` to the text before its fence and `after` to the text after its closing fence.
function(readme_next_block text language prefix found code before after)
  set(fence "```")
  string(FIND "${text}" "${fence}${language}\n${prefix}" start)
  if(start EQUAL -1)
    set(${found} FALSE PARENT_SCOPE)
    return()
  endif()
  string(SUBSTRING "${text}" 0 ${start} head)
  string(LENGTH "${fence}${language}\n" opening)
  math(EXPR codeStart "${start} + ${opening}")
  string(SUBSTRING "${text}" ${codeStart} -1 tail)
  string(FIND "${tail}" "${fence}" end)
  string(SUBSTRING "${tail}" 0 ${end} block)
  math(EXPR end "${end} + 3")
  string(SUBSTRING "${tail}" ${end} -1 tail)
  set(${found} TRUE PARENT_SCOPE)
  set(${code} "${block}" PARENT_SCOPE)
  set(${before} "${head}" PARENT_SCOPE)
  set(${after} "${tail}" PARENT_SCOPE)
endfunction()
