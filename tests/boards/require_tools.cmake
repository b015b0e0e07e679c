# boards.toolchain: fails, naming what is missing and how to get it, when the firmware cannot be
# built or run here. Arguments: -DTOOLS="name=path;..." (a path is empty when not found).
set(_missing "")
foreach(t IN LISTS TOOLS)
  string(REPLACE "=" ";" t "${t}")
  list(GET t 0 _name)
  list(LENGTH t _n)
  set(_path "")
  if(_n GREATER 1)
    list(GET t 1 _path)
  endif()
  if(_path STREQUAL "" OR _path MATCHES "NOTFOUND$" OR NOT EXISTS "${_path}")
    list(APPEND _missing ${_name})
  else()
    message(STATUS "${_name}: ${_path}")
  endif()
endforeach()
if(_missing)
  message(FATAL_ERROR "missing for the firmware tests: ${_missing}. Run tools/setup.sh (Debian "
    "packages gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib "
    "qemu-system-arm), then configure the build again.")
endif()
