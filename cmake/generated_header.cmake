# qsmf_generated_header(OUT SCRIPT PYTHON COMMENT): OUT is written by `PYTHON SCRIPT OUT` whenever
# the script changes. The firmware's cross build and the host tests generate the same tables
# from boards/common/gen_*.py, each in its own build tree.
function(qsmf_generated_header out script python comment)
  get_filename_component(dir ${out} DIRECTORY)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${python} ${script} ${out}
    DEPENDS ${script}
    COMMENT "${comment}")
endfunction()
