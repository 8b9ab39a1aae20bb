# robot-sim (issue 7): the simulated robot starts on a free port, serves, and exits cleanly after
# --duration; wrong command lines exit 2 naming the option.
add_test(NAME cli.robot_sim.duration COMMAND ${_cli_run} robot-sim --port 0 --duration 0.3)
set_tests_properties(cli.robot_sim.duration PROPERTIES LABELS unit TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "robot-sim: listening on 127\\.0\\.0\\.1:[1-9][0-9]* \\(25 mm/s, 100 Hz\\).*robot-sim: stopped after 0\\.[3-9][0-9]* s: 0 poses sent")
add_test(NAME cli.robot_sim.json COMMAND ${_cli_run} robot-sim --port 0 --velocity 10 --rate 50 --duration 0.2 --json)
set_tests_properties(cli.robot_sim.json PROPERTIES LABELS unit TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "\\(10 mm/s, 50 Hz\\).*\"commands\": \\[\\].*\"phase\": \"IDLE\".*\"port\": [1-9][0-9]*,.*\"targets_received\": 0")
foreach(_case "no_port|robot-sim|--port P is required"
              "bad_port|robot-sim;--port;70000|--port needs an integer 0 to 65535, got '70000'"
              "bad_velocity|robot-sim;--port;0;--velocity;fast|--velocity needs a number > 0, got 'fast'"
              "zero_velocity|robot-sim;--port;0;--velocity;0|--velocity needs a number > 0"
              "bad_duration|robot-sim;--port;0;--duration;-1|--duration needs a number >= 0"
              "bad_rate|robot-sim;--port;0;--rate;5000|rate must be 1 to 1000 Hz")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.robot_sim.exit2.${_name} 2 "${_args}")
  set_tests_properties(cli.robot_sim.exit2.${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
# robot-sim --plant (issue 7): the simulated robot coupled to the paper plant starts at the plant's
# needle base, 0.5 mm + the 120 mm needle before the foam's entry point (0, 30, 5) mm, and steps it.
add_test(NAME cli.robot_sim.plant COMMAND ${_cli_run} robot-sim --port 0 --plant --duration 0.5 --json)
set_tests_properties(cli.robot_sim.plant PROPERTIES LABELS unit TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "plant of scenario 'paper' \\(markers as POINT TissueMarkers, needle base at -120\\.5, 30, 5 mm\\).*\"plant_failures\": 0,.*\"plant_steps\": [1-9][0-9]*,")
add_test(NAME cli.robot_sim.plant_named COMMAND ${_cli_run} robot-sim --port 0 --plant paper --marker-device FoamMarkers --duration 0.2)
set_tests_properties(cli.robot_sim.plant_named PROPERTIES LABELS unit TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "plant of scenario 'paper' \\(markers as POINT FoamMarkers,.*robot-sim: stopped after .* plant steps \\(0 failed\\)")
foreach(_case "scenario_without_plant|robot-sim;--port;0;paper|needs --plant"
              "device_without_plant|robot-sim;--port;0;--marker-device;M|--marker-device needs --plant"
              "long_marker_device|robot-sim;--port;0;--plant;--marker-device;ABCDEFGHIJKLMNOPQRSTU|the marker device name must be 1 to 20 characters"
              "two_scenarios|robot-sim;--port;0;--plant;paper;other|unexpected argument 'other'")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.robot_sim.exit2.${_name} 2 "${_args}")
  set_tests_properties(cli.robot_sim.exit2.${_name} PROPERTIES PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
needlesteer_cli_exit_test(cli.robot_sim.exit1.missing_scenario 1 "robot-sim;--port;0;--plant;/nonexistent/scenario.json")
set_tests_properties(cli.robot_sim.exit1.missing_scenario PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/scenario\\.json")
