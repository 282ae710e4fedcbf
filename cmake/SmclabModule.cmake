# smclab_module(<name> SOURCES ... DEPS ...): one static library per module, smclab_<name>.
function(smclab_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(smclab_${name} STATIC ${M_SOURCES})
  target_include_directories(smclab_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(smclab_${name} PUBLIC ${M_DEPS})
  set_target_properties(smclab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
