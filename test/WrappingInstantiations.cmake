# The ITK wrapping macros the module's .wrap files use, emulated: each .wrap file becomes a C++
# file of explicit instantiations of every class and template argument list it names (and a
# completeness check of every plain class), so a build without ITK's Python wrapping (Debian's
# ITK) still proves that the wrapping names only what compiles. Types as ITK's wrapping spells them: ITKT_/ITKM_ for UC, SS, US, F, D, RGBUC and their 2D and
# 3D images; every type an ITK build may enable is on, so each combination is checked.
set(ITK_WRAP_IMAGE_DIMS 2 3)
set(WRAP_ITK_INTEGRAL UC SS US)
set(WRAP_ITK_REAL F D)
set(WRAP_ITK_SCALAR ${WRAP_ITK_INTEGRAL} ${WRAP_ITK_REAL})
set(WRAP_ITK_RGB RGBUC)
set(ITKT_RGBUC "itk::RGBPixel<unsigned char>")
set(ITKT_UC "unsigned char")
set(ITKT_SS "signed short")
set(ITKT_US "unsigned short")
set(ITKT_F "float")
set(ITKT_D "double")
foreach(t UC SS US F D RGBUC)
  set(ITKM_${t} "${t}")
  foreach(d ${ITK_WRAP_IMAGE_DIMS})
    set(ITKT_I${t}${d} "itk::Image<${ITKT_${t}}, ${d}>")
    set(ITKM_I${t}${d} "I${t}${d}")
  endforeach()
endforeach()

macro(itk_wrap_include header)
  string(APPEND uos_wrap_includes "#include \"${header}\"\n")
endmacro()

# A class's header is its name (itk::Xxx in itkXxx.h) unless WRAPPER_AUTO_INCLUDE_HEADERS is off.
macro(uos_wrap_auto_include class)
  if(WRAPPER_AUTO_INCLUDE_HEADERS)
    string(REGEX REPLACE "^itk::" "itk" uos_wrap_header "${class}")
    string(APPEND uos_wrap_includes "#include \"${uos_wrap_header}.h\"\n")
  endif()
endmacro()

macro(itk_wrap_class class)
  set(uos_wrap_class "${class}")
  uos_wrap_auto_include("${class}")
endmacro()

# A class that is not a template: it must name a complete type.
macro(itk_wrap_simple_class class)
  uos_wrap_auto_include("${class}")
  string(APPEND uos_wrap_instances "static_assert(sizeof(${class}) > 0, \"${class} is a complete type\");\n")
endmacro()

macro(itk_wrap_template mangle types)
  string(APPEND uos_wrap_instances "// ${mangle}\ntemplate class ${uos_wrap_class}<${types}>;\n")
endmacro()

# itk_wrap_image_filter(types count [dimensions]): count images of each type, in every wrapped
# dimension or those of the condition (a dimension, a list such as "2;3", or "2+").
macro(itk_wrap_image_filter types count)
  set(uos_wrap_dims ${ITK_WRAP_IMAGE_DIMS})
  if(${ARGC} GREATER 2)
    set(uos_wrap_condition "${ARGV2}")
    set(uos_wrap_dims "")
    foreach(d ${ITK_WRAP_IMAGE_DIMS})
      if(uos_wrap_condition MATCHES "^([0-9])\\+$")
        if(NOT d LESS CMAKE_MATCH_1)
          list(APPEND uos_wrap_dims ${d})
        endif()
      elseif(d IN_LIST uos_wrap_condition)
        list(APPEND uos_wrap_dims ${d})
      endif()
    endforeach()
  endif()
  foreach(t ${types})
    foreach(d ${uos_wrap_dims})
      set(uos_wrap_mangle "")
      set(uos_wrap_types "")
      foreach(i RANGE 1 ${count})
        string(APPEND uos_wrap_mangle "${ITKM_I${t}${d}}")
        list(APPEND uos_wrap_types "${ITKT_I${t}${d}}")
      endforeach()
      string(REPLACE ";" ", " uos_wrap_types "${uos_wrap_types}")
      itk_wrap_template("${uos_wrap_mangle}" "${uos_wrap_types}")
    endforeach()
  endforeach()
endmacro()

macro(itk_end_wrap_class)
endmacro()

# Writes `output`, the explicit instantiations of `wrap_file` (rewritten only when they change).
function(uos_wrap_instantiations wrap_file output)
  set(uos_wrap_includes "")
  set(uos_wrap_instances "")
  set(WRAPPER_AUTO_INCLUDE_HEADERS ON)
  include(${wrap_file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${wrap_file})
  file(CONFIGURE OUTPUT ${output} @ONLY CONTENT
    "// Generated from ${wrap_file} by test/WrappingInstantiations.cmake.\n${uos_wrap_includes}\n${uos_wrap_instances}")
endfunction()
