# Command-line behaviour of needlesteer-cli, run as a user would.
set(_cli $<TARGET_FILE:needlesteer-cli>)
# Tests run the CLI through tests/app/run_cli.cmake: a PASS_REGULAR_EXPRESSION makes ctest ignore the exit
# status, so the wrapper fails a run that does not exit 0 and withholds its output from the pattern.
set(_cli_run ${CMAKE_COMMAND} -DCLI=${_cli} -DLOGDIR=${CMAKE_CURRENT_BINARY_DIR}/cli_logs
  -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake --)
# A test that runs needlesteer-cli with ARGS (a ;-list) and passes when it exits with CODE and prints
# a message on stderr (tests/app/expect_exit.cmake); callers add a PASS_REGULAR_EXPRESSION on the message.
function(needlesteer_cli_exit_test name code args)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} "-DARGS=${args}" -DEXPECT=${code}
    -DLOG=${CMAKE_CURRENT_BINARY_DIR}/cli_logs/${name}.log -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()
add_test(NAME cli.harness COMMAND ${CMAKE_COMMAND} -DHERE=${CMAKE_CURRENT_SOURCE_DIR}
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/cli_harness -P ${CMAKE_CURRENT_SOURCE_DIR}/check_harness.cmake)
set_tests_properties(cli.harness PROPERTIES LABELS unit)
# Issue 18: a name that is not UTF-8 (byte 0xFF from the shell) aborted `--json` (nlohmann type_error 316) and lost
# the run's output; it is written as U+FFFD and the command exits 0 (checked by "&& echo EXIT_OK").
add_test(NAME cli.insert.non_utf8_name COMMAND sh -c
  "'$<TARGET_FILE:needlesteer-cli>' insert --scenario paper --set \"name=$(printf '\\377')\" --set max_commands=3 --json && echo EXIT_OK")
set_tests_properties(cli.insert.non_utf8_name PROPERTIES LABELS unit ENVIRONMENT "OPENBLAS_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION "\"scenario\": \"�\".*EXIT_OK")
add_test(NAME cli.version COMMAND ${_cli_run} --version)
set_tests_properties(cli.version PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^needlesteer-cli ${PROJECT_VERSION}\n$")
add_test(NAME cli.help COMMAND ${_cli_run} --help)
set_tests_properties(cli.help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "Commands:.*version.*demo.*bench")
add_test(NAME cli.version_json COMMAND ${_cli_run} version --json)
set_tests_properties(cli.version_json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "\"VTK\": \"9\\.1")
# Wrong command lines exit with status 2 and say what is wrong.
foreach(_case "unknown-subcommand:frobnicate" "bad-option:version;--frobnicate" "bad-top-option:--frobnicate"
              "missing-value-style:version;--json=1")
  string(REPLACE ":" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  needlesteer_cli_exit_test(cli.exit2.${_name} 2 "${_args}")
endforeach()
# solve: runs a scene file (docs/scene-format.md); bad files exit 1 with the file's message, bad command lines 2.
set(_scenes ${PROJECT_SOURCE_DIR}/tests/data/scenes)
add_test(NAME cli.solve.json COMMAND ${_cli_run} solve ${_scenes}/paper_insertion.json --json)
set_tests_properties(cli.solve.json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"constraints\": \\[.*\"lambda\": \\[.*\"law\": \"bilateral\".*\"role\": \"robot_base\".*\"law\": \"sliding\".*\"coupling_points\": [1-9].*\"points\": {.*\"marker:12\".*\"needle_tip\": {.*\"position_m\": \\[.*\"punctured\": true.*\"steps\": 80.*\"timings_ms\": {.*\"cc\".*\"cd\".*\"fm\".*\"max\".*\"median\".*\"sc\".*\"total\".*\"units\": {.*\"position\": \"m\"")
add_test(NAME cli.solve.human COMMAND ${_cli_run} solve ${_scenes}/cantilever_needle.json --steps 5)
set_tests_properties(cli.solve.human PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "5 steps.*Final positions \\[mm\\]:.*needle_tip.*Punctured: no.*robot_base +bilateral.*Timings per step \\[ms\\].*total")
# The elastica through solve (issue 17): a constant tip dead load of PL²/EI = 1, 2, 5, 10 on the paper's needle,
# in one step; the tip within 0.5 % of Bisshopp & Drucker's w/L and u/L (x = L(1 − u/L), z = −L w/L, L = 0.12 m).
# ALPHA|X_MIN|X_MAX|Z_MIN|Z_MAX, from w/L 0.30172, 0.49346, 0.71379, 0.81061 and u/L 0.05643, 0.16064, 0.38763, 0.55500.
foreach(_case "1|0.1131945|0.1132622|-0.0363874|-0.0360254" "2|0.1006268|0.1008196|-0.0595113|-0.0589191"
              "5|0.0732518|0.0737170|-0.0860831|-0.0852265" "10|0.0530670|0.0537330|-0.0977596|-0.0967868")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _alpha)
  list(GET _parts 1 _xmin)
  list(GET _parts 2 _xmax)
  list(GET _parts 3 _zmin)
  list(GET _parts 4 _zmax)
  add_test(NAME cli.solve.elastica_alpha${_alpha} COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
    "-DARGS=solve;${_scenes}/elastica_alpha${_alpha}.json;--json"
    "-DCHECKS=newton.converged=ON|points.needle_tip.position_m.0>=${_xmin}|points.needle_tip.position_m.0<=${_xmax}|points.needle_tip.position_m.2>=${_zmin}|points.needle_tip.position_m.2<=${_zmax}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
  set_tests_properties(cli.solve.elastica_alpha${_alpha} PROPERTIES LABELS unit)
endforeach()
# Another needle, pose and direction: 18 G, 200 mm, base at (10, 20, 30) mm along (1, 1, 0), α = 5 (the tip's
# offsets along the axis and below the base within 0.5 % of u/L and w/L, in x, y and z).
add_test(NAME cli.solve.elastica_18g_alpha5 COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
  "-DARGS=solve;${_scenes}/elastica_18g_alpha5.json;--json"
  "-DCHECKS=newton.converged=ON|points.needle_tip.position_m.0>=0.0963281|points.needle_tip.position_m.0<=0.0968763|points.needle_tip.position_m.1>=0.1063281|points.needle_tip.position_m.1<=0.1068763|points.needle_tip.position_m.2>=-0.1134718|points.needle_tip.position_m.2<=-0.1120442"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
set_tests_properties(cli.solve.elastica_18g_alpha5 PROPERTIES LABELS unit)
# One linearised step (the paper's scheme, the default) cannot take that load: rolled back, saying what would.
needlesteer_cli_exit_test(cli.solve.elastica_one_step 1 "solve;${_scenes}/elastica_alpha1_one_step.json")
set_tests_properties(cli.solve.elastica_one_step PROPERTIES PASS_REGULAR_EXPRESSION
  "step 1 of 1: simulation step rolled back: the needle node [0-9]+ would move [0-9.]+ mm in one step \\(divergence\\); a large load or motion needs steps iterated to equilibrium \\(solver newton_iterations > 1\\)")
needlesteer_cli_exit_test(cli.solve.bad_scene 1 "solve;${_scenes}/bad_negative.json")
# Issue 18: --steps 2147483647 ran until killed; a scenario key given twice was kept silently.
needlesteer_cli_exit_test(cli.solve.too_many_steps 2 "solve;${_scenes}/cantilever_needle.json;--steps;2000000")
set_tests_properties(cli.solve.too_many_steps PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "exit 2: needlesteer-cli: solve: --steps must be at most 1000000, got 2000000")
set_tests_properties(cli.solve.bad_scene PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "exit 1: needlesteer-cli: solve: [^\n]*bad_negative.json: /needle/outer_diameter: must be > 0, got -1")
foreach(_case "bad-option:solve;${_scenes}/cantilever_needle.json;--frobnicate"
              "bad-steps:solve;${_scenes}/cantilever_needle.json;--steps;ten" "missing-scene:solve")
  string(REPLACE ":" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  needlesteer_cli_exit_test(cli.solve.exit2.${_name} 2 "${_args}")
endforeach()
# phantom and import (issue 5): the demo phantom read back in both formats, real DICOM files from
# python3-pydicom, and failures that exit 1 with the file's message or 2 for a wrong command line.
set(_phantom_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_phantom)
add_test(NAME cli.phantom.both COMMAND ${_cli_run} phantom --out ${_phantom_dir} --seed 3 --json)
set_tests_properties(cli.phantom.both PROPERTIES LABELS unit FIXTURES_SETUP cli_phantom PASS_REGULAR_EXPRESSION
  "\"dicom_files\": 40.*\"ground_truth\": \"[^\"]*ground_truth.json\".*\"markers\": 25.*\"obstacle\": true.*\"seed\": 3.*\"size\": \\[[ \n]*260,[ \n]*140,[ \n]*40")
add_test(NAME cli.phantom.nrrd_only
  COMMAND ${_cli_run} phantom --out ${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_nrrd --format nrrd --no-obstacle --json)
set_tests_properties(cli.phantom.nrrd_only PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"dicom\": \"\".*\"nrrd\": \"[^\"]*phantom.nrrd\".*\"obstacle\": false")
# Another set-up (issue 16): foam size, marker grid, pose and spacing on the command line, echoed in its JSON.
add_test(NAME cli.phantom.geometry COMMAND ${_cli_run} phantom --out ${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_geometry
  --format nrrd --size 60x30x8 --markers 3x3 --pose 10,0,5 --spacing 1 --json)
set_tests_properties(cli.phantom.geometry PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"foam_mm\": \\[[ \n]*60(\\.0)?,[ \n]*30(\\.0)?,[ \n]*8(\\.0)?[ \n]*\\].*\"marker_grid\": \\[[ \n]*3,[ \n]*3[ \n]*\\].*\"markers\": 9.*\"pose_deg\": \\[[ \n]*10(\\.0)?,[ \n]*0(\\.0)?,[ \n]*5(\\.0)?[ \n]*\\].*\"spacing_mm\": \\[[ \n]*1(\\.0)?,")
# NAME|ARGS|EXPECTED: wrong geometry exits 2 naming the option and what it accepts, before making anything.
foreach(_case "size_form|--size;100x50|--size needs LxWxH"
              "size_range|--size;500x50x15|--size LxWxH: the foam's length must be 5 … 400 mm, got 500"
              "markers_few|--markers;1x2|--markers COLSxROWS: .*3 … 100 markers"
              "markers_close|--size;40x30x10;--markers;10x2|--markers COLSxROWS: 10 columns .*at least 4 mm"
              "thread_deep|--thread;118,10|--thread DEPTH,OFFSET: the thread's depth must be 1 … 115 mm"
              "pose_range|--pose;0,200,0|--pose RX,RY,RZ: the pose's ry must be -180 … 180 degrees"
              "spacing_range|--spacing;0.05|--spacing MM: the voxel size must be 0.1 … 2 mm"
              "too_many_voxels|--size;400x400x400;--spacing;0.1|--size/--spacing: the image would be .* million voxels")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.phantom.exit2.${_name} 2 "phantom;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_bad;${_args}")
  set_tests_properties(cli.phantom.exit2.${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
add_test(NAME cli.import.phantom_nrrd COMMAND ${_cli_run} import ${_phantom_dir}/phantom.nrrd --json)
set_tests_properties(cli.import.phantom_nrrd PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  PASS_REGULAR_EXPRESSION "\"format\": \"NRRD\".*\"origin_mm\": \\[[ \n]*-4.75,.*\"size\": \\[[ \n]*260,[ \n]*140,[ \n]*40.*\"warnings\": \\[\\]")
add_test(NAME cli.import.phantom_dicom COMMAND ${_cli_run} import ${_phantom_dir}/dicom --json)
set_tests_properties(cli.import.phantom_dicom PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  PASS_REGULAR_EXPRESSION "\"format\": \"DICOM series\".*\"modality\": \"CT\".*\"series\": \\[.*\"slices\": 40.*\"size\": \\[[ \n]*260,[ \n]*140,[ \n]*40")
add_test(NAME cli.import.phantom_human COMMAND ${_cli_run} import ${_phantom_dir}/phantom.nrrd)
set_tests_properties(cli.import.phantom_human PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  PASS_REGULAR_EXPRESSION "size +260 × 140 × 40 voxels.*spacing +0.5, 0.5, 0.5 mm")
set(_pydicom /usr/lib/python3/dist-packages/pydicom/data/test_files)
if(EXISTS ${_pydicom}/CT_small.dcm)
  add_test(NAME cli.import.ct_small COMMAND ${_cli_run} import ${_pydicom}/CT_small.dcm --json)
  set_tests_properties(cli.import.ct_small PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
    "\"format\": \"DICOM\".*\"modality\": \"CT\".*\"origin_mm\": \\[[ \n]*-158.135803,.*\"size\": \\[[ \n]*128,[ \n]*128,[ \n]*1.*\"value_range\": \\[[ \n]*-896,[ \n]*1167")
  add_test(NAME cli.import.gap COMMAND ${_cli_run} import ${_pydicom}/dicomdirtests/77654033/CT2 --json)
  set_tests_properties(cli.import.gap PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "\"missing_slices\": 161.*\"warnings\": \\[[ \n]*\"missing slices: a gap of 202.5 mm")
  # NAME|ARGS|EXPECTED (a regular expression on the command's messages)
  foreach(_case "several_series|import;${_pydicom}/dicomdirtests/98892001;--recursive;--json|holds 2 DICOM series.*16302.0.2.*16302.0.6"
                "truncated|import;${_pydicom}/MR_truncated.dcm|MR_truncated.dcm': it is truncated"
                "gdcm_abort|import;${_pydicom}/rtdose_1frame.dcm|rtdose_1frame.dcm': GDCM aborted")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _name)
    list(GET _parts -1 _expect)
    list(SUBLIST _parts 1 -1 _args)
    list(POP_BACK _args)
    needlesteer_cli_exit_test(cli.import.exit1.${_name} 1 "${_args}")
    set_tests_properties(cli.import.exit1.${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expect}")
  endforeach()
endif()
needlesteer_cli_exit_test(cli.import.exit1.missing 1 "import;${CMAKE_CURRENT_BINARY_DIR}/no_such.nrrd")
set_tests_properties(cli.import.exit1.missing PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "exit 1: needlesteer-cli: import: cannot import '[^']*no_such.nrrd': no such file or folder")
foreach(_case "import.exit2.no_path|import" "import.exit2.bad_option|import;x.nrrd;--frobnicate"
              "phantom.exit2.no_out|phantom"
              "phantom.exit2.bad_format|phantom;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_bad;--format;jpeg"
              "phantom.exit2.bad_seed|phantom;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_phantom_bad;--seed;-3")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  needlesteer_cli_exit_test(cli.${_name} 2 "${_args}")
endforeach()
# segment (issue 5): the phantom written by cli.phantom.both, segmented into labels and geometry.
add_test(NAME cli.segment.phantom_json
  COMMAND ${_cli_run} segment ${_phantom_dir}/phantom.nrrd --out ${CMAKE_CURRENT_BINARY_DIR}/cli_segment --json)
set_tests_properties(cli.segment.phantom_json PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  FIXTURES_SETUP cli_segment PASS_REGULAR_EXPRESSION
  "\"centerline_length_mm\": (79|80)\\.[0-9]+.*\"geometry\": \"[^\"]*geometry.json\".*\"labels\": \"[^\"]*labels.nrrd\".*\"markers\": 25.*\"obstacles\": 1.*\"warnings\": \\[\\]")
add_test(NAME cli.segment.phantom_dicom_human COMMAND ${_cli_run} segment ${_phantom_dir}/dicom --out ${CMAKE_CURRENT_BINARY_DIR}/cli_segment_dicom)
set_tests_properties(cli.segment.phantom_dicom_human PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom
  PASS_REGULAR_EXPRESSION "foam +7[0-9.]+ mm³.*markers +25.*obstacles +1")
add_test(NAME cli.segment.labels_readable COMMAND ${_cli_run} import ${CMAKE_CURRENT_BINARY_DIR}/cli_segment/labels.nrrd --json)
set_tests_properties(cli.segment.labels_readable PROPERTIES LABELS unit FIXTURES_REQUIRED cli_segment
  PASS_REGULAR_EXPRESSION "\"size\": \\[[ \n]*260,[ \n]*140,[ \n]*40.*\"value_range\": \\[[ \n]*0,[ \n]*4")
needlesteer_cli_exit_test(cli.segment.exit1.missing 1 "segment;${CMAKE_CURRENT_BINARY_DIR}/no_such.nrrd;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_segment_bad")
set_tests_properties(cli.segment.exit1.missing PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "exit 1: needlesteer-cli: segment: cannot import '[^']*no_such.nrrd'")
needlesteer_cli_exit_test(cli.segment.exit2.no_out 2 "segment;x.nrrd")
# insert (issue 4): the closed loop of Fig. 11 on the built-in scenario and on a file; bad keys.
set(_scenarios ${PROJECT_SOURCE_DIR}/tests/data/scenarios)
add_test(NAME cli.insert.json
  COMMAND ${_cli_run} insert --scenario paper --controller tissue.E=1040 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_insert --json)
# With the controller's E 20 % off, it must reach with a mean tip error under 1.0 mm (issue 17; the paper's figure
# is 1.1 mm; measured 0.383 mm, docs/validation.md).
set_tests_properties(cli.insert.json PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"commands\": [1-9][0-9]*,.*\"commands_per_second\": [0-9.e+]+,.*\"final_depth_mm\": 7[0-9]\\..*\"jacobian_space\": \"constraint\".*\"max_error_mm\": [0-9.e+-]+.*\"mean_error_mm\": 0\\.[0-9]+[,\n].*\"phase_ms\": {[^}]*\"cc\".*\"cd\".*\"fm\".*\"sc\".*\"total\".*\"shaft_max_error_mm\".*\"shaft_mean_error_mm\".*\"status\": \"reached\"")
add_test(NAME cli.insert.file COMMAND ${_cli_run} insert --scenario ${_scenarios}/softer_controller.json --plant markers.noise=5e-5)
set_tests_properties(cli.insert.file PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "scenario softer-controller: .*tip error in the plant: mean 0\\.[0-9]+ mm.*commands/s")
needlesteer_cli_exit_test(cli.insert.exit2.bad_key 2 "insert;--controller;tissue.Young=1000")
set_tests_properties(cli.insert.exit2.bad_key PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "controller.tissue.Young")
needlesteer_cli_exit_test(cli.insert.exit1.bad_file 1 "insert;--scenario;${_scenarios}/bad_key.json")
set_tests_properties(cli.insert.exit1.bad_file PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "bad_key.json: .*plant.tissue.Young")
# mesh (issue 5): the phantom meshed by CGAL near a target count and by the paper's 2592-element box mesher.
add_test(NAME cli.mesh.cgal_json
  COMMAND ${_cli_run} mesh ${_phantom_dir}/phantom.nrrd --out ${CMAKE_CURRENT_BINARY_DIR}/cli_mesh --target-tets 5000 --json)
set_tests_properties(cli.mesh.cgal_json PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom PASS_REGULAR_EXPRESSION
  "\"markers_bound\": 25.*\"mesher\": \"cgal\".*\"quality\": {.*\"dihedral_deg\": {.*\"radius_edge\": {.*\"tets\": [2-9][0-9][0-9][0-9],.*\"trajectory_outside\": 0")
add_test(NAME cli.mesh.box_human COMMAND ${_cli_run} mesh ${_phantom_dir}/phantom.nrrd --out ${CMAKE_CURRENT_BINARY_DIR}/cli_mesh_box --box)
set_tests_properties(cli.mesh.box_human PROPERTIES LABELS unit FIXTURES_REQUIRED cli_phantom PASS_REGULAR_EXPRESSION
  "tetrahedra +2592 on 700 nodes, 72000 mm³.*dihedral +18\\.43[0-9]* … 90°.*markers +25 bound.*trajectory +[0-9]+ points embedded, 0 outside")
foreach(_case "no_out|mesh;x.nrrd" "bad_target|mesh;x.nrrd;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_mesh_bad;--target-tets;100"
              "box_and_target|mesh;x.nrrd;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_mesh_bad;--box;--target-tets;5000")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(SUBLIST _parts 1 -1 _args)
  needlesteer_cli_exit_test(cli.mesh.exit2.${_name} 2 "${_args}")
endforeach()
# sweep and bench --scenario (issue 4): the sensitivity study in parallel, and the closed-loop benchmark.
add_test(NAME cli.sweep.mu_n
  COMMAND ${_cli_run} sweep --scenario paper --param mu_n --values 0.1,1.0 --max-commands 80
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep --json)
set_tests_properties(cli.sweep.mu_n PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"param\": \"mu_n\".*\"runs\": \\[.*\"value\": \"0\\.1\",[^}]*\"status\": \"progressing\",[^}]*\"mean_error_mm\": [0-9.e+-]+,[^}]*\"max_error_mm\"[^}]*\"shaft_mean_error_mm\"[^}]*\"shaft_max_error_mm\"[^}]*\"final_depth_mm\"[^}]*\"commands\": [1-9][0-9]*,[^}]*\"commands_per_second\".*\"value\": \"1\\.0\",[^}]*\"status\": \"stuck\"")
add_test(NAME cli.sweep.human
  COMMAND ${_cli_run} sweep --param d_n --values 0.005 --max-commands 20 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_human)
set_tests_properties(cli.sweep.human PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "controller d_n \\(1 runs.*value +status +mean\\(mm\\).*0\\.005 +[a-z]+ +[0-9.]+")
foreach(_case "bad_param|sweep;--param;mu_x;--values;1;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad|controller.mu_x"
              "bad_value|sweep;--param;mu_n;--values;0.1,abc;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad|'abc'"
              "no_values|sweep;--param;mu_n;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad|--values"
              "bad_max|sweep;--param;mu_n;--values;0.1;--max-commands;0;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad|--max-commands")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _expect)
  list(SUBLIST _parts 1 -1 _args)
  list(POP_BACK _args)
  needlesteer_cli_exit_test(cli.sweep.exit2.${_name} 2 "${_args}")
  set_tests_properties(cli.sweep.exit2.${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expect}")
endforeach()
needlesteer_cli_exit_test(cli.sweep.exit1.bad_file 1
  "sweep;--scenario;${_scenarios}/bad_key.json;--param;mu_n;--values;0.1;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad")
set_tests_properties(cli.sweep.exit1.bad_file PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "bad_key.json")
add_test(NAME cli.bench.scenario COMMAND ${_cli_run} bench --scenario paper --commands 40 --json)
set_tests_properties(cli.bench.scenario PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "\"commands_per_second\": [0-9.e+]+,.*\"constraint_space_speedup\": [0-9.e+]+,.*\"motion_space_commands_per_second\": [0-9.e+]+,.*\"phase_ms\": {[^}]*\"cc\"[^}]*\"cd\"[^}]*\"fm\"[^}]*\"sc\"[^}]*\"total\"")
# Converged steps (issue 17): their iterations per step and the cost against the one-step scheme, in one run.
add_test(NAME cli.bench.newton COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} "-DARGS=bench;--mode;warped;--steps;5;--newton;30;--json"
  "-DCHECKS=warped.iterations_per_step.max<=1|warped_newton.newton_iterations=30|warped_newton.iterations_per_step.median>=2|warped_newton.iterations_per_step.max<=30|warped_newton.cost_per_step>=1"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_bounds.cmake)
set_tests_properties(cli.bench.newton PROPERTIES LABELS unit ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
needlesteer_cli_exit_test(cli.bench.exit2.newton_one 2 "bench;--newton;1")
set_tests_properties(cli.bench.exit2.newton_one PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "--newton must be an integer >= 2, got '1'")
needlesteer_cli_exit_test(cli.bench.exit2.commands_without_scenario 2 "bench;--commands;10")
set_tests_properties(cli.bench.exit2.commands_without_scenario PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "--scenario")
# The headless demo (scripts/demo.sh without a display): the closed loop on the paper scenario reaches its end.
add_test(NAME cli.demo.json COMMAND ${_cli_run} demo --json)
set_tests_properties(cli.demo.json PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "OPENBLAS_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION "\"status\": \"reached\"")
# Further CLI tests, one file per subject (tests_<subject>.cmake), using the helpers above.
file(GLOB _cli_test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests_*.cmake)
foreach(_f ${_cli_test_files})
  include(${_f})
endforeach()
