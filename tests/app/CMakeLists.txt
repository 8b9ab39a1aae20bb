# Command-line behaviour of needlesteer-cli, run as a user would.
set(_cli $<TARGET_FILE:needlesteer-cli>)
add_test(NAME cli.version COMMAND ${_cli} --version)
set_tests_properties(cli.version PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^needlesteer-cli ${PROJECT_VERSION}\n$")
add_test(NAME cli.help COMMAND ${_cli} --help)
set_tests_properties(cli.help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "Commands:.*version.*demo.*bench")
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
# solve: runs a scene file (docs/scene-format.md); bad files exit 1 with the file's message, bad command lines 2.
set(_scenes ${PROJECT_SOURCE_DIR}/tests/data/scenes)
add_test(NAME cli.solve.json COMMAND ${_cli} solve ${_scenes}/paper_insertion.json --json)
set_tests_properties(cli.solve.json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"constraints\": \\[.*\"lambda\": \\[.*\"law\": \"bilateral\".*\"role\": \"robot_base\".*\"law\": \"sliding\".*\"coupling_points\": [1-9].*\"points\": {.*\"marker:12\".*\"needle_tip\": {.*\"position_m\": \\[.*\"punctured\": true.*\"steps\": 80.*\"timings_ms\": {.*\"cc\".*\"cd\".*\"fm\".*\"max\".*\"median\".*\"sc\".*\"total\".*\"units\": {.*\"position\": \"m\"")
add_test(NAME cli.solve.human COMMAND ${_cli} solve ${_scenes}/cantilever_needle.json --steps 5)
set_tests_properties(cli.solve.human PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "5 steps.*Final positions \\[mm\\]:.*needle_tip.*Punctured: no.*robot_base +bilateral.*Timings per step \\[ms\\].*total")
add_test(NAME cli.solve.bad_scene
  COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} "-DARGS=solve;${_scenes}/bad_negative.json" -DEXPECT=1
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.solve.bad_scene PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "exit 1: needlesteer-cli: solve: [^\n]*bad_negative.json: /needle/outer_diameter: must be > 0, got -1")
foreach(_case "bad-option:solve;${_scenes}/cantilever_needle.json;--frobnicate"
              "bad-steps:solve;${_scenes}/cantilever_needle.json;--steps;ten" "missing-scene:solve")
  string(REPLACE ":" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  add_test(NAME cli.solve.exit2.${_name}
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} "-DARGS=${_args}" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.solve.exit2.${_name} PROPERTIES LABELS unit)
endforeach()
