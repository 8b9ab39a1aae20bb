# The report files of insert and sweep (issue 4): JSON, CSV and PNG plots written into --out DIR, checked by
# tests/app/check_report_files.cmake (PNG signature and IHDR size, text contents). A short scenario (150
# commands, about 20 mm of the paper's insertion) keeps insert to a few seconds.
set(_report_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_report)
set(_short_scenario ${CMAKE_CURRENT_BINARY_DIR}/short_scenario.json)
file(WRITE ${_short_scenario} "{\"name\": \"short\", \"max_commands\": 150}\n")
add_test(NAME cli.report.insert
  COMMAND ${_cli_run} insert --scenario ${_short_scenario} --out ${_report_dir}/insert --json)
set_tests_properties(cli.report.insert PROPERTIES LABELS unit FIXTURES_SETUP cli_report_insert
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1" PASS_REGULAR_EXPRESSION "\"commands\": 150,.*\"scenario\": \"short\"")
add_test(NAME cli.report.insert_files COMMAND ${CMAKE_COMMAND} -DDIR=${_report_dir}/insert
  "-DPNGS=error_depth.png:960:540|paths.png:960:900"
  "-DTEXTS=report.json:\"mean_error_mm\": [0-9.e+-]+|timeseries.csv:^command,depth_mm,tip_error_mm,.*\n149,"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_files.cmake)
set_tests_properties(cli.report.insert_files PROPERTIES LABELS unit FIXTURES_REQUIRED cli_report_insert)
# --set takes scenario keys (the threaded loop of Fig. 6, a shorter run); a bad one is named.
add_test(NAME cli.report.insert_set
  COMMAND ${_cli_run} insert --scenario paper --set loop.mode=threaded --set max_commands=60 --json)
set_tests_properties(cli.report.insert_set PROPERTIES LABELS unit ENVIRONMENT "OPENBLAS_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION "\"commands\": 60,.*\"loop\": \"threaded\"")
needlesteer_cli_exit_test(cli.report.insert_set_bad 2 "insert;--scenario;paper;--set;loop.max_lead=0;--json")
set_tests_properties(cli.report.insert_set_bad PROPERTIES PASS_REGULAR_EXPRESSION "loop.max_lead")
add_test(NAME cli.report.sweep
  COMMAND ${_cli_run} sweep --param tissue.E --values 1040,1560 --max-commands 40 --out ${_report_dir}/sweep --json)
set_tests_properties(cli.report.sweep PROPERTIES LABELS unit FIXTURES_SETUP cli_report_sweep
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1" PASS_REGULAR_EXPRESSION "\"plot\": \"[^\"]*sweep.png\"")
add_test(NAME cli.report.sweep_files COMMAND ${CMAKE_COMMAND} -DDIR=${_report_dir}/sweep
  "-DPNGS=sweep.png:960:540" "-DTEXTS=sweep.csv:^value,status,mean_error_mm.*\n1040,.*\n1560,"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_files.cmake)
set_tests_properties(cli.report.sweep_files PROPERTIES LABELS unit FIXTURES_REQUIRED cli_report_sweep)
# mesh on segment's label image (issue 5): labels.nrrd and geometry.json from cli.segment.phantom_json, meshed
# without segmenting again, give the same box mesh and hand-over (byte for byte) as meshing the CT itself.
set(_segment_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_segment)
add_test(NAME cli.report.mesh_labels_box
  COMMAND ${_cli_run} mesh ${_segment_dir}/labels.nrrd --out ${_report_dir}/mesh_labels_box --box)
set_tests_properties(cli.report.mesh_labels_box PROPERTIES LABELS unit FIXTURES_REQUIRED cli_segment
  FIXTURES_SETUP cli_report_mesh_labels PASS_REGULAR_EXPRESSION
  "\\(box, from the label image\\):.*tetrahedra +2592 on 700 nodes, 72000 mm³.*markers +25 bound.*trajectory +[1-9][0-9]* points embedded, 0 outside")
add_test(NAME cli.report.mesh_ct_box COMMAND ${_cli_run} mesh ${_phantom_dir}/phantom.nrrd --out ${_report_dir}/mesh_ct_box --box)
set_tests_properties(cli.report.mesh_ct_box PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  FIXTURES_SETUP cli_report_mesh_ct PASS_REGULAR_EXPRESSION "\\(box, segmented\\):")
foreach(_f handover.json mesh.vtu)
  add_test(NAME cli.report.mesh_labels_same_${_f} COMMAND ${CMAKE_COMMAND} -E compare_files
    ${_report_dir}/mesh_labels_box/${_f} ${_report_dir}/mesh_ct_box/${_f})
  set_tests_properties(cli.report.mesh_labels_same_${_f} PROPERTIES LABELS unit
    FIXTURES_REQUIRED "cli_report_mesh_labels;cli_report_mesh_ct")
endforeach()
add_test(NAME cli.report.mesh_labels_cgal
  COMMAND ${_cli_run} mesh ${_segment_dir}/labels.nrrd --out ${_report_dir}/mesh_labels_cgal --target-tets 5000 --json)
set_tests_properties(cli.report.mesh_labels_cgal PROPERTIES LABELS unit FIXTURES_REQUIRED cli_segment PASS_REGULAR_EXPRESSION
  "\"geometry\": \"[^\"]*cli_segment/geometry.json\".*\"input\": \"labels\".*\"markers_bound\": 25.*\"mesher\": \"cgal\".*\"tets\": [2-9][0-9][0-9][0-9],.*\"trajectory_outside\": 0.*\"warnings\": \\[\\]")
# A label image alone (no geometry.json beside it): meshed, bounds from its labels, and a warning.
add_test(NAME cli.report.copy_lonely_labels COMMAND ${CMAKE_COMMAND} -E copy ${_segment_dir}/labels.nrrd ${_report_dir}/lonely/labels.nrrd)
set_tests_properties(cli.report.copy_lonely_labels PROPERTIES LABELS unit FIXTURES_REQUIRED cli_segment
  FIXTURES_SETUP cli_report_lonely)
add_test(NAME cli.report.mesh_lonely_labels
  COMMAND ${_cli_run} mesh ${_report_dir}/lonely/labels.nrrd --out ${_report_dir}/mesh_lonely --box)
set_tests_properties(cli.report.mesh_lonely_labels PROPERTIES LABELS unit FIXTURES_REQUIRED cli_report_lonely
  PASS_REGULAR_EXPRESSION "tetrahedra +2592 on 700 nodes, 72000 mm³.*markers +0 bound.*warning: no geometry.json beside the label image")
