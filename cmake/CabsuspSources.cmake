# SPDX-License-Identifier: Apache-2.0
# cabsusp_target_sources_abs(<target> <out-var>)
#   The sources of <target> as absolute paths, for builds that compile the same files
#   outside that target (the FMU's position-independent copy of the firmware, the
#   PowerPC cabsusp-ctl): a source the firmware adds is picked up without a change there.
function(cabsusp_target_sources_abs target out)
  get_target_property(_src ${target} SOURCES)
  get_target_property(_dir ${target} SOURCE_DIR)
  set(_abs)
  foreach(_s IN LISTS _src)
    if(IS_ABSOLUTE "${_s}")
      list(APPEND _abs "${_s}")
    else()
      list(APPEND _abs "${_dir}/${_s}")
    endif()
  endforeach()
  set(${out} ${_abs} PARENT_SCOPE)
endfunction()
