# Installs the project to a scratch prefix and builds a tiny user project and the
# program of examples/ against it with find_package(gyronoise): proves the install and
# export rules.
get_directory_property(_compile_opts DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
set(_flags "")
if(GYRONOISE_SANITIZE)
  set(_flags "-fsanitize=address,undefined")
endif()
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_FLAGS=${_flags}
    -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 600)
