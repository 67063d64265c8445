# forcenet_add_build_id(TARGET): TARGET's sources can include "build_id.hpp",
# which defines FORCENET_BUILD_ID as the commit of the source tree (see
# build_id.cmake). The id is looked up at every build; the header changes,
# and what includes it recompiles, only when the commit does. Keep the
# include in one small source file of the target.
set(_forcenet_build_id_script "${CMAKE_CURRENT_LIST_DIR}/build_id.cmake")
function(forcenet_add_build_id target)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
  add_custom_target(${target}_build_id
                    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${dir}/build_id.hpp
                            -P ${_forcenet_build_id_script}
                    BYPRODUCTS ${dir}/build_id.hpp
                    COMMENT "The commit ${target} is built from")
  add_dependencies(${target} ${target}_build_id)
  target_include_directories(${target} PRIVATE "${dir}")
endfunction()
