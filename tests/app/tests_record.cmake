# replay (issue 7): a recording written by hand to docs/recording-format.md, made into a file by the
# sqlite3 command-line tool, summarised and exported; bad files exit 1 naming the file, bad command lines 2.
set(_rec_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_replay)
set(_rec ${_rec_dir}/hand_written_v1.nsrec)
find_program(_sqlite3_cli sqlite3)
if(_sqlite3_cli)
  add_test(NAME cli.replay.make_recording COMMAND sh -c
    "rm -rf '${_rec_dir}' && mkdir -p '${_rec_dir}' && '${_sqlite3_cli}' -bail '${_rec}' '.read ${PROJECT_SOURCE_DIR}/tests/data/recordings/hand_written_v1.sql'")
  set_tests_properties(cli.replay.make_recording PROPERTIES LABELS unit FIXTURES_SETUP cli_replay)
  # The same file with pages 2–5 (schema_info and the first tables) overwritten with zeros.
  add_test(NAME cli.replay.make_damaged COMMAND sh -c
    "cp '${_rec}' '${_rec_dir}/damaged.nsrec' && dd if=/dev/zero of='${_rec_dir}/damaged.nsrec' bs=4096 seek=1 count=4 conv=notrunc")
  set_tests_properties(cli.replay.make_damaged PROPERTIES LABELS unit FIXTURES_REQUIRED cli_replay
    FIXTURES_SETUP cli_replay_damaged)
  needlesteer_cli_exit_test(cli.replay.exit1.damaged 1 "replay;${_rec_dir}/damaged.nsrec;--json")
  set_tests_properties(cli.replay.exit1.damaged PROPERTIES LABELS unit FIXTURES_REQUIRED cli_replay_damaged
    PASS_REGULAR_EXPRESSION "cannot open recording '[^']*damaged.nsrec': the file is damaged")
  add_test(NAME cli.replay.json COMMAND ${_cli_run} replay ${_rec} --json)
  set_tests_properties(cli.replay.json PROPERTIES LABELS unit FIXTURES_REQUIRED cli_replay PASS_REGULAR_EXPRESSION
    "\"commands\": 3,.*\"duration_s\": 0\\.04,.*\"events\": 2,.*\"final_depth_mm\": 0\\.6[0-9]*,.*\"final_error_mm\": 0\\.42[0-9]*,.*\"frames\": 2,.*\"observations\": 1,.*\"schema_version\": 1,.*\"started_utc\": \"2026-12-13T04:30:00\\.000Z\",.*\"status\": \"reached\"")
  add_test(NAME cli.replay.csv COMMAND ${_cli_run} replay ${_rec} --csv ${_rec_dir}/csv)
  set_tests_properties(cli.replay.csv PROPERTIES LABELS unit FIXTURES_REQUIRED cli_replay PASS_REGULAR_EXPRESSION
    "commands +3\n.*final error +0\\.42 mm.*status +reached.*wrote [^\n]*robot_commands\\.csv.*wrote [^\n]*controller_states\\.csv")
endif()
needlesteer_cli_exit_test(cli.replay.exit1.missing 1 "replay;${CMAKE_CURRENT_BINARY_DIR}/no_such.nsrec")
set_tests_properties(cli.replay.exit1.missing PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "exit 1: needlesteer-cli: replay: cannot open recording '[^']*no_such.nsrec': no such file")
needlesteer_cli_exit_test(cli.replay.exit1.not_sqlite 1 "replay;${PROJECT_SOURCE_DIR}/tests/data/recordings/hand_written_v1.sql")
set_tests_properties(cli.replay.exit1.not_sqlite PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "replay: cannot open recording '[^']*hand_written_v1.sql': not an SQLite file")
needlesteer_cli_exit_test(cli.replay.exit2.no_file 2 "replay")
needlesteer_cli_exit_test(cli.replay.exit2.bad_option 2 "replay;x.nsrec;--frobnicate")
# calibrate-camera (issue 7): OpenCV's own chessboard photographs (Debian's opencv-doc), checked against
# the calibration OpenCV's calibration sample wrote for them (left_intrinsics.yml: fx = fy = 535.9,
# cx = 342.3, cy = 235.6, RMS 0.393 px with a fixed aspect ratio).
set(_ocv_data /usr/share/doc/opencv-doc/examples/data)
if(EXISTS ${_ocv_data}/left_intrinsics.yml)
  add_test(NAME cli.calibrate_camera.json COMMAND ${_cli_run} calibrate-camera --images "${_ocv_data}/left[0-9][0-9].jpg"
    --board 9x6 --square 25 --fix-aspect-ratio --out ${CMAKE_CURRENT_BINARY_DIR}/cli_camera/left.yml --json)
  set_tests_properties(cli.calibrate_camera.json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
    "\"cx\": 34[0-4]\\.[0-9]+,.*\"cy\": 23[3-8]\\.[0-9]+,.*\"distortion\": \\[.*\"fx\": 53[0-9]\\.[0-9]+,.*\"fy\": 53[0-9]\\.[0-9]+,.*\"image_size\": \\[[ \n]*640,[ \n]*480.*\"images_used\": \\[.*left14\\.jpg\".*\"rms_px\": 0\\.(3[6-9]|4[0-3])[0-9]*")
  add_test(NAME cli.calibrate_camera.human COMMAND ${_cli_run} calibrate-camera --images "${_ocv_data}/left0[1-5].jpg"
    --board 9x6 --square 25 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_camera/left5.yml)
  set_tests_properties(cli.calibrate_camera.human PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
    "calibrated from 5 of 5 images \\(640 × 480 px\\).*fx [0-9.]+ +fy.*RMS reprojection error 0\\.[0-9]+ px.*saved [^\n]*left5.yml")
  needlesteer_cli_exit_test(cli.calibrate_camera.exit1.wrong_board 1
    "calibrate-camera;--images;${_ocv_data}/left0[1-3].jpg;--board;12x11;--square;25;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_camera/bad.yml")
  set_tests_properties(cli.calibrate_camera.exit1.wrong_board PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
    "found it in 0 of 3")
endif()
needlesteer_cli_exit_test(cli.calibrate_camera.exit1.no_images 1
  "calibrate-camera;--images;${CMAKE_CURRENT_BINARY_DIR}/no_such_*.jpg;--board;9x6;--square;25;--out;x.yml")
set_tests_properties(cli.calibrate_camera.exit1.no_images PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "no image matches '[^']*no_such_\\*.jpg'")
foreach(_case "bad_board|calibrate-camera;--images;a.jpg;--board;9by6;--square;25;--out;x.yml|--board"
              "bad_square|calibrate-camera;--images;a.jpg;--board;9x6;--square;-2;--out;x.yml|--square"
              "no_out|calibrate-camera;--images;a.jpg;--board;9x6;--square;25|--out")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.calibrate_camera.exit2.${_name} 2 "${_args}")
  set_tests_properties(cli.calibrate_camera.exit2.${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
