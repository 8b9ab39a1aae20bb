# Command-line behaviour of needlesteer-cli, run as a user would.
set(_cli $<TARGET_FILE:needlesteer-cli>)
add_test(NAME cli.version COMMAND ${_cli} --version)
set_tests_properties(cli.version PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^needlesteer-cli ${PROJECT_VERSION}\n$")
add_test(NAME cli.help COMMAND ${_cli} --help)
set_tests_properties(cli.help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "Commands:.*version.*demo")
add_test(NAME cli.version_json COMMAND ${_cli} version --json)
set_tests_properties(cli.version_json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "\"VTK\": \"9\\.1")
# Wrong command lines exit with status 2 and say what is wrong.
foreach(_case "unknown-subcommand:frobnicate" "bad-option:version;--frobnicate" "bad-top-option:--frobnicate"
              "missing-value-style:version;--json=1")
  string(REPLACE ":" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  add_test(NAME cli.exit2.${_name}
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} "-DARGS=${_args}" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.exit2.${_name} PROPERTIES LABELS unit)
endforeach()
