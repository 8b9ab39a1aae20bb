# plan, insert --case and bench --case (issue 16): a case planned from the phantom of cli.phantom.both in one
# go (box mesher: the paper's 2592 elements, its 25 markers, the 16 nodes of the foam's corner edges), then
# the closed loop and its benchmark on that case's own model; wrong command lines exit 2, bad inputs 1.
set(_plan_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_plan)
set(_plan_case ${_plan_dir}/phantom.nscase)
add_test(NAME cli.plan.box COMMAND ${_cli_run} plan ${_phantom_dir}/phantom.nrrd --out ${_plan_case} --box --json)
set_tests_properties(cli.plan.box PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom FIXTURES_SETUP cli_plan
  PASS_REGULAR_EXPRESSION
  "\"case\": \"[^\"]*phantom.nscase\".*\"markers\": 25,.*\"mesher\": \"box\",.*\"name\": \"phantom\",.*\"nodes\": 700,.*\"supports\": 16,.*\"supports_selector\": \"corner-edges\".*\"tets\": 2592,.*\"trajectory\": {.*\"length_mm\": (79|80)(\\.[0-9]*)?.*\"points_outside_mesh\": 0.*\"warnings\": \\[\\]")
add_test(NAME cli.plan.dicom_faces COMMAND ${_cli_run} plan ${_phantom_dir}/dicom --out ${_plan_dir}/faces.nscase --box
  --supports faces:length-,thickness-)
set_tests_properties(cli.plan.dicom_faces PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom PASS_REGULAR_EXPRESSION
  "case 'faces', box mesher.*tetrahedra +2592 on 700 nodes.*markers +25.*supports +[1-9][0-9]* nodes \\(faces:length-,thickness-\\).*trajectory +(79|80)(\\.[0-9]*)? mm from the thread")
add_test(NAME cli.insert.case
  COMMAND ${_cli_run} insert --case ${_plan_case} --set max_commands=60 --out ${_plan_dir}/insert --json)
set_tests_properties(cli.insert.case PROPERTIES LABELS unit FIXTURES_REQUIRED cli_plan FIXTURES_SETUP cli_plan_insert
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1" PASS_REGULAR_EXPRESSION
  "\"case\": \"[^\"]*phantom.nscase\",.*\"commands\": [1-9][0-9]*,.*\"commands_per_second\": [0-9.e+]+,.*\"max_error_mm\": [0-9.e+-]+,.*\"mean_error_mm\": [0-9.e+-]+,.*\"model\": {[^}]*\"markers\": 25,[^}]*\"nodes\": 700,[^}]*\"supports\": 16,[^}]*\"tets\": 2592[^}]*}.*\"scenario\": \"phantom\".*\"status\": \"[a-z]+\"")
add_test(NAME cli.insert.case_files COMMAND ${CMAKE_COMMAND} -DDIR=${_plan_dir}/insert
  "-DPNGS=error_depth.png:960:540|paths.png:960:900"
  "-DTEXTS=report.json:\"case\": \"[^\"]*phantom.nscase\"|timeseries.csv:^command,depth_mm,tip_error_mm,"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_files.cmake)
set_tests_properties(cli.insert.case_files PROPERTIES LABELS unit FIXTURES_REQUIRED cli_plan_insert)
add_test(NAME cli.bench.case COMMAND ${_cli_run} bench --case ${_plan_case} --commands 20 --json)
set_tests_properties(cli.bench.case PROPERTIES LABELS unit FIXTURES_REQUIRED cli_plan ENVIRONMENT "OPENBLAS_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION
  "\"case\": \"[^\"]*phantom.nscase\",.*\"commands_per_second\": [0-9.e+]+,.*\"constraint_space_speedup\": [0-9.e+]+,.*\"model\": {[^}]*\"tets\": 2592[^}]*}.*\"motion_space_commands_per_second\": [0-9.e+]+,.*\"phase_ms\": {[^}]*\"cc\"[^}]*\"cd\"[^}]*\"fm\"[^}]*\"sc\"[^}]*\"total\".*\"warped_cache_mb\": {[^}]*\"budget_each\": 256\.0,[^}]*\"controller\": [0-9.e+-]+,[^}]*\"plant\": [0-9.e+-]+")
# The box mesher refuses a foam turned on the table (its box of bounds would be the wrong shape).
set(_tilted_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_tilted)
add_test(NAME cli.plan.tilted_phantom COMMAND ${_cli_run} phantom --out ${_tilted_dir} --format nrrd --pose 15,10,0 --json)
set_tests_properties(cli.plan.tilted_phantom PROPERTIES LABELS unit FIXTURES_SETUP cli_phantom_tilted)
needlesteer_cli_exit_test(cli.plan.exit1.box_tilted 1 "plan;${_tilted_dir}/phantom.nrrd;--out;${_plan_dir}/tilted.nscase;--box")
set_tests_properties(cli.plan.exit1.box_tilted PROPERTIES FIXTURES_REQUIRED cli_phantom_tilted PASS_REGULAR_EXPRESSION
  "exit 1: needlesteer-cli: plan: [^\n]*phantom.nrrd: the box mesher cannot mesh this foam: .*use the CGAL mesher")
# NAME|ARGS|EXPECTED: files that are not a CT of the phantom, a case that is not there.
set(_segment_labels ${CMAKE_CURRENT_BINARY_DIR}/cli_segment/labels.nrrd)
foreach(_case "plan.exit1.not_an_image|plan;${_scenarios}/softer_controller.json;--out;${_plan_dir}/bad.nscase|plan: [^\n]*softer_controller.json"
              "plan.exit1.labels_not_ct|plan;${_segment_labels};--out;${_plan_dir}/bad.nscase;--box|plan: [^\n]*labels.nrrd: cannot segment"
              "insert.exit1.missing_case|insert;--case;${_plan_dir}/no_such.nscase|insert: [^\n]*no_such.nscase: no such case folder"
              "bench.exit1.missing_case|bench;--case;${_plan_dir}/no_such.nscase|bench: [^\n]*no_such.nscase: no such case folder")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.${_name} 1 "${_args}")
  set_tests_properties(cli.${_name} PROPERTIES PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
set_tests_properties(cli.plan.exit1.labels_not_ct PROPERTIES FIXTURES_REQUIRED cli_segment)
# NAME|ARGS|EXPECTED: wrong command lines.
foreach(_case "plan.exit2.no_out|plan;x.nrrd|--out CASE is required"
              "plan.exit2.box_and_target|plan;x.nrrd;--out;${_plan_dir}/bad.nscase;--box;--target-tets;5000|--box and --target-tets exclude each other"
              "plan.exit2.bad_target|plan;x.nrrd;--out;${_plan_dir}/bad.nscase;--target-tets;100|--target-tets needs an integer 2500"
              "plan.exit2.bad_supports|plan;x.nrrd;--out;${_plan_dir}/bad.nscase;--supports;edges|--supports must be corner-edges, faces:FACE,… or indices:I,…, got 'edges'"
              "plan.exit2.bad_face|plan;x.nrrd;--out;${_plan_dir}/bad.nscase;--supports;faces:top|unknown face 'top'"
              "plan.exit2.bad_index|plan;x.nrrd;--out;${_plan_dir}/bad.nscase;--supports;indices:0,-5|'-5' is not a node index"
              "insert.exit2.case_and_scenario|insert;--case;${_plan_case};--scenario;paper|--case and --scenario exclude each other"
              "bench.exit2.case_and_scenario|bench;--case;${_plan_case};--scenario;paper|--case and --scenario exclude each other"
              "bench.exit2.case_and_steps|bench;--case;${_plan_case};--steps;10|do not take --mode, --steps or --newton"
              "insert.exit2.plant_case_alone|insert;--plant-case;${_plan_case}|--plant-case needs --case")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.${_name} 2 "${_args}")
  set_tests_properties(cli.${_name} PROPERTIES PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()

# End to end on phantoms other than the paper's set-up (issue 16's acceptance): phantom -> plan -> insert --case
# reaches within the paper's figures (tip error mean <= 0.75 mm, max <= 1.2 mm, §VI). NAME|PHANTOM|PLAN: a
# smaller, thicker foam with 4 x 3 markers and another thread, box mesher; a foam of another size and thread
# with 5 x 3 markers lying obliquely in the scanner (12 and -10 degrees about x and y, 20 about z), CGAL mesher
# (its faceted surface is where the tip used to slide in without a puncture).
set(_bounds "status=reached|mean_error_mm<=0.75|max_error_mm<=1.2")
foreach(_case "thick_box|--size~100x50x15~--markers~4x3~--thread~60,5|--box"
              "oblique_cgal|--size~110x55x12~--markers~5x3~--thread~70,-6~--pose~12,-10,20|--target-tets~10000")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _phantom_args)
  list(GET _parts 2 _plan_args)
  string(REPLACE "~" ";" _phantom_args "${_phantom_args}")
  string(REPLACE "~" ";" _plan_args "${_plan_args}")
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_e2e_${_name})
  add_test(NAME cli.e2e.${_name}.phantom COMMAND ${_cli_run} phantom --out ${_dir}/ct --format nrrd ${_phantom_args})
  set_tests_properties(cli.e2e.${_name}.phantom PROPERTIES LABELS unit FIXTURES_SETUP cli_e2e_${_name}_ct)
  add_test(NAME cli.e2e.${_name}.plan COMMAND ${_cli_run} plan ${_dir}/ct/phantom.nrrd --out ${_dir}/case.nscase ${_plan_args})
  set_tests_properties(cli.e2e.${_name}.plan PROPERTIES LABELS unit FIXTURES_REQUIRED cli_e2e_${_name}_ct
    FIXTURES_SETUP cli_e2e_${_name}_case)
  add_test(NAME cli.e2e.${_name}.insert COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
    "-DARGS=insert;--case;${_dir}/case.nscase;--out;${_dir}/run;--json" "-DCHECKS=${_bounds}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
  set_tests_properties(cli.e2e.${_name}.insert PROPERTIES LABELS unit FIXTURES_REQUIRED cli_e2e_${_name}_case
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endforeach()
# A plant that is not the controller's twin: the paper's phantom planned by CGAL (about 10 000 tetrahedra, 4
# times the box's 2592) as the plant, the box plan of cli.plan.box as the controller. It must reach; its
# errors are the first measure of the loop against a model other than its own (docs/validation.md).
set(_pair_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_plant_case)
add_test(NAME cli.plant_case.plan COMMAND ${_cli_run} plan ${_phantom_dir}/phantom.nrrd --out ${_pair_dir}/cgal.nscase --target-tets 10000)
set_tests_properties(cli.plant_case.plan PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom FIXTURES_SETUP cli_plant_case)
add_test(NAME cli.plant_case.insert COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
  "-DARGS=insert;--case;${_plan_case};--plant-case;${_pair_dir}/cgal.nscase;--out;${_pair_dir}/run;--json"
  "-DCHECKS=status=reached|model.tets=2592|plant_model.tets>=3*model.tets"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
set_tests_properties(cli.plant_case.insert PROPERTIES LABELS unit FIXTURES_REQUIRED "cli_plan;cli_plant_case"
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
# A real mesh's size (issue 16: 25 000 tetrahedra must run): the paper's phantom meshed by CGAL on about
# 25 500 tetrahedra. Its point load indents the entry face 5 mm before the force reaches p_f; that is no
# stall of the insertion (the controller's stall detection starts at the puncture). It must reach; its errors
# are not yet the paper's figures on every such mesh (docs/validation.md), so they are reported, not bounded.
set(_big_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_plan_25k)
add_test(NAME cli.e2e.cgal_25k.plan COMMAND ${_cli_run} plan ${_phantom_dir}/phantom.nrrd --out ${_big_dir}/case.nscase --target-tets 27000)
set_tests_properties(cli.e2e.cgal_25k.plan PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom FIXTURES_SETUP cli_plan_25k)
add_test(NAME cli.e2e.cgal_25k.insert COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
  "-DARGS=insert;--case;${_big_dir}/case.nscase;--out;${_big_dir}/run;--json"
  "-DCHECKS=status=reached|model.tets>=25000" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
set_tests_properties(cli.e2e.cgal_25k.insert PROPERTIES LABELS unit FIXTURES_REQUIRED cli_plan_25k
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1" TIMEOUT 900)
