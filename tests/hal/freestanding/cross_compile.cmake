# Compiles each of SOURCES with CXX and FLAGS into OUT/; fails on the first error.
file(MAKE_DIRECTORY ${OUT})
foreach(src IN LISTS SOURCES)
  get_filename_component(name ${src} NAME_WE)
  execute_process(COMMAND ${CXX} ${FLAGS} -c ${src} -o ${OUT}/${name}.o
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${src} does not compile freestanding for this target:\n${out}${err}")
  endif()
endforeach()
list(LENGTH SOURCES n)
message(STATUS "${n} translation units compiled freestanding")
