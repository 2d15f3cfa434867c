# Test folders mirror the libraries: tests/<module>/*_test.cc -> sfsat_<module>_tests,
# linked with that library, the libraries named after LIBS, and tests/testing (the
# synthetic scenes shared by the suites). tests/integration runs the renderer, the
# tracker and the metrics together on rendered scenes.
# Tests find third-party data through SFSAT_SHARED_DATA_DIR (default: testdata/ in the
# repository, testdata/README.md); a test whose data is missing fails, it never skips.
sfsat_link_include_folder(${CMAKE_BINARY_DIR}/include/sfsat_testing tests/testing)
add_library(sfsat_testing INTERFACE)
target_include_directories(sfsat_testing INTERFACE ${CMAKE_BINARY_DIR}/include/sfsat_testing)
target_link_libraries(sfsat_testing INTERFACE sfsat_core GTest::gtest GTest::gmock)

# The main() of every test binary: the allocator settings of the CLI, then GoogleTest.
add_library(sfsat_test_main STATIC test_main.cc)
target_link_libraries(sfsat_test_main PUBLIC sfsat_core GTest::gtest)
sfsat_set_warnings(sfsat_test_main)

function(sfsat_add_tests folder)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  set(target sfsat_${folder}_tests)
  add_executable(${target} ${test_sources})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} sfsat_testing sfsat_test_main)
  target_compile_definitions(${target} PRIVATE
    SFSAT_SHARED_DATA_DIR="${SFSAT_SHARED_DATA_DIR}"
    SFSAT_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test_tmp")
  sfsat_set_warnings(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

sfsat_add_tests(core LIBS sfsat_core)
sfsat_add_tests(ground_truth LIBS sfsat_ground_truth)
sfsat_add_tests(renderer LIBS sfsat_renderer)
sfsat_add_tests(scenarios LIBS sfsat_scenarios sfsat_renderer)
sfsat_add_tests(sfs LIBS sfsat_sfs)
sfsat_add_tests(align LIBS sfsat_align)
sfsat_add_tests(track LIBS sfsat_track)
# The metrics' and reports' test scenes pose a model through the tracker's kinematic chain.
sfsat_add_tests(metrics LIBS sfsat_metrics sfsat_align)
sfsat_add_tests(reports LIBS sfsat_reports sfsat_align)
sfsat_add_tests(integration LIBS sfsat_renderer sfsat_track sfsat_metrics)
sfsat_add_tests(pipeline LIBS sfsat_pipeline)
# The modeling stage; its rendered tests render avatars, the output round trip
# reads back with the metrics' reader.
sfsat_add_tests(model LIBS sfsat_model sfsat_renderer sfsat_scenarios sfsat_metrics)

add_subdirectory(layering)

# End-to-end CLI runs on a tiny rendered sequence: render -> hull -> eval against gt/.
set(cli_dir ${CMAKE_BINARY_DIR}/test_tmp/cli)
add_test(NAME cli.render_kick_small
         COMMAND sfsat render ci/kick_small -o ${cli_dir}/kick_small --cameras 8 --size 320x240
                 --frames 4 --quiet)
set_tests_properties(cli.render_kick_small PROPERTIES FIXTURES_SETUP cli_kick_small TIMEOUT 300)
add_test(NAME cli.hull_kick_small
         COMMAND sfsat hull ${cli_dir}/kick_small --frame 2 -o ${cli_dir}/kick_small_hull)
set_tests_properties(cli.hull_kick_small PROPERTIES FIXTURES_REQUIRED cli_kick_small TIMEOUT 300)
add_test(NAME cli.eval_hull_kick_small
         COMMAND sfsat eval hull ${cli_dir}/kick_small --frame 2 -o ${cli_dir}/kick_small_eval)
set_tests_properties(cli.eval_hull_kick_small PROPERTIES FIXTURES_REQUIRED cli_kick_small
                     TIMEOUT 300 PASS_REGULAR_EXPRESSION "hull IoU +0\\.[6-9]")
# Conservative carving contains the shape: (almost) every reference surface
# sample lies in an occupied voxel (strict test, no tolerance).
add_test(NAME cli.eval_hull_conservative_small
         COMMAND sfsat eval hull ${cli_dir}/kick_small --frame 2 --conservative --no-csps)
set_tests_properties(cli.eval_hull_conservative_small PROPERTIES FIXTURES_REQUIRED cli_kick_small
                     TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "conservative.*mesh inside hull \\(strict\\) +(1\\.0000|0\\.99)")
# CSP visibility at every sample (the default shares it every 10 mm along an edge)
# runs end to end, and a negative spacing is an error naming the key. The hull
# commands take the `sfs.*` keys of sfsat track.
add_test(NAME cli.eval_hull_csp_visibility_spacing_small
         COMMAND sfsat eval hull ${cli_dir}/kick_small --frame 2
                 --set sfs.csps.visibility_spacing_m=0)
set_tests_properties(cli.eval_hull_csp_visibility_spacing_small PROPERTIES
                     FIXTURES_REQUIRED cli_kick_small TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "CSPs within 1 voxel +0\\.[5-9]")
add_test(NAME cli.hull_rejects_negative_csp_visibility_spacing
         COMMAND sfsat hull ${cli_dir}/kick_small --frame 2 -o ${cli_dir}/none
                 --set sfs.csps.visibility_spacing_m=-1)
set_tests_properties(cli.hull_rejects_negative_csp_visibility_spacing PROPERTIES
                     PASS_REGULAR_EXPRESSION
                     "hull options: sfs.csps.visibility_spacing_m: expected >= 0")
add_test(NAME cli.hull_rejects_unknown_option
         COMMAND sfsat hull ${cli_dir}/kick_small --frame 2 -o ${cli_dir}/none
                 --set sfs.hull.voxel_size_mm=5)
set_tests_properties(cli.hull_rejects_unknown_option PROPERTIES
                     PASS_REGULAR_EXPRESSION
                     "--set sfs.hull.voxel_size_mm=5: sfs.hull.voxel_size_mm: unknown option")
# The option tables print without the required arguments.
add_test(NAME cli.track_options_table COMMAND sfsat track --options-table)
set_tests_properties(cli.track_options_table PROPERTIES
                     PASS_REGULAR_EXPRESSION "\\| `sfs.hull.voxel_size_m` \\| 0.01 \\| m \\|")
add_test(NAME cli.hull_options_table COMMAND sfsat hull --options-table)
set_tests_properties(cli.hull_options_table PROPERTIES
                     PASS_REGULAR_EXPRESSION "\\| `sfs.hull.voxel_size_m` \\| 0.005 \\| m \\|")
add_test(NAME cli.render_rejects_unknown_scenario
         COMMAND sfsat render no_such_scenario -o ${cli_dir}/none)
set_tests_properties(cli.render_rejects_unknown_scenario PROPERTIES
                     PASS_REGULAR_EXPRESSION "scenario 'no_such_scenario' not found")

# Determinism of the whole render command: the same scenario and seed twice give
# byte-identical sequences (images, masks, labels, depth, calibration, ground
# truth, contact sheet; not config.json, which records run times), with the
# harsh noise profile so sensor noise and calibration error take part; another
# seed changes images and masks.
foreach(run same_a same_b other)
  set(seed 7)
  if(run STREQUAL "other")
    set(seed 8)
  endif()
  add_test(NAME cli.render_seed_${run}
           COMMAND sfsat render ci/kick_small -o ${cli_dir}/seed_${run} --frames 3 --noise harsh
                   --seed ${seed} --quiet)
  set_tests_properties(cli.render_seed_${run} PROPERTIES FIXTURES_SETUP cli_seed_runs TIMEOUT 300)
endforeach()
add_test(NAME cli.render_same_seed_is_byte_identical
         COMMAND ${CMAKE_COMMAND} -DSAME_A=${cli_dir}/seed_same_a -DSAME_B=${cli_dir}/seed_same_b
                 -DOTHER=${cli_dir}/seed_other -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_sequence_dirs.cmake)
set_tests_properties(cli.render_same_seed_is_byte_identical PROPERTIES
                     FIXTURES_REQUIRED cli_seed_runs TIMEOUT 120)

# Tracking end to end on small images: the oracle model from a turntable frame,
# then KICK tracked with it and scored: MPJPE under 10 mm, joint rotation RMS
# under 3 degrees, no lost frame (about 1.5 mm and 0.66 degrees at 8x320x240).
add_test(NAME cli.render_turntable_small
         COMMAND sfsat render ci/turntable_small -o ${cli_dir}/turntable_small --cameras 8
                 --size 320x240 --frames 2 --quiet)
set_tests_properties(cli.render_turntable_small PROPERTIES FIXTURES_SETUP cli_turntable_small
                     TIMEOUT 300)
add_test(NAME cli.render_kick_track_small
         COMMAND sfsat render ci/kick_small -o ${cli_dir}/kick_track_small --cameras 8
                 --size 320x240 --quiet)
set_tests_properties(cli.render_kick_track_small PROPERTIES FIXTURES_SETUP cli_kick_track_small
                     TIMEOUT 300)
add_test(NAME cli.model_oracle_small
         COMMAND sfsat model oracle ${cli_dir}/turntable_small --frame 0 -o ${cli_dir}/model_small)
set_tests_properties(cli.model_oracle_small PROPERTIES FIXTURES_REQUIRED cli_turntable_small
                     FIXTURES_SETUP cli_model_small TIMEOUT 300)
add_test(NAME cli.track_kick_small
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_small_track --quiet)
set_tests_properties(cli.track_kick_small PROPERTIES
                     FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
                     FIXTURES_SETUP cli_kick_small_track TIMEOUT 600)
# The collision test at the true poses flags none; tracking from the true state (an
# ablation) says so in its outputs and starts within a few millimetres.
add_test(NAME cli.eval_collisions_kick_small
         COMMAND sfsat eval collisions ${cli_dir}/model_small ${cli_dir}/kick_track_small)
set_tests_properties(cli.eval_collisions_kick_small PROPERTIES
                     FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "true poses flagged as colliding: 0 of [0-9]+ frames")
add_test(NAME cli.track_kick_small_init_oracle
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small --init oracle
                 --frames 0:1 -o ${cli_dir}/kick_small_init_oracle)
set_tests_properties(cli.track_kick_small_init_oracle PROPERTIES
                     FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
                     FIXTURES_SETUP cli_kick_small_init_oracle TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "starting from the true state of frame 0")
add_test(NAME cli.track_init_oracle_is_labelled
         COMMAND ${CMAKE_COMMAND} -E cat ${cli_dir}/kick_small_init_oracle/config.json)
set_tests_properties(cli.track_init_oracle_is_labelled PROPERTIES
                     FIXTURES_REQUIRED cli_kick_small_init_oracle
                     PASS_REGULAR_EXPRESSION "\"state_source\": \"oracle\"")
add_test(NAME cli.eval_track_init_oracle_small
         COMMAND sfsat eval track ${cli_dir}/kick_small_init_oracle ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_small_init_oracle_eval.json)
set_tests_properties(cli.eval_track_init_oracle_small PROPERTIES
                     FIXTURES_REQUIRED cli_kick_small_init_oracle TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "MPJPE mean / median / max +[0-9]\\.[0-9] /")
# Results do not depend on the thread count: KICK tracked on 1 and on 3 threads gives the
# same state.csv, byte for byte.
foreach(threads 1 3)
  add_test(NAME cli.track_kick_small_threads_${threads}
           COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                   -o ${cli_dir}/kick_small_threads_${threads} --threads ${threads} --quiet)
  set_tests_properties(cli.track_kick_small_threads_${threads} PROPERTIES
                       FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
                       FIXTURES_SETUP cli_kick_small_threads TIMEOUT 600)
endforeach()
add_test(NAME cli.track_state_independent_of_threads
         COMMAND ${CMAKE_COMMAND} -E compare_files ${cli_dir}/kick_small_threads_1/state.csv
                 ${cli_dir}/kick_small_threads_3/state.csv)
set_tests_properties(cli.track_state_independent_of_threads PROPERTIES
                     FIXTURES_REQUIRED cli_kick_small_threads)
# Trunk segments (beyond the paper): the oracle model split at the spine and chest,
# tracked and scored like the paper's.
add_test(NAME cli.model_oracle_trunk_small
         COMMAND sfsat model oracle ${cli_dir}/turntable_small --frame 0
                 -o ${cli_dir}/model_trunk_small --trunk-joints spine,chest)
set_tests_properties(cli.model_oracle_trunk_small PROPERTIES FIXTURES_REQUIRED cli_turntable_small
                     FIXTURES_SETUP cli_model_trunk_small TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "11 parts, 10 joints \\(28 DOF\\)")
add_test(NAME cli.model_oracle_rejects_limb_trunk_joint
         COMMAND sfsat model oracle ${cli_dir}/turntable_small --frame 0
                 -o ${cli_dir}/none --trunk-joints spine,left_elbow)
set_tests_properties(cli.model_oracle_rejects_limb_trunk_joint PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_small
                     PASS_REGULAR_EXPRESSION "trunk_joints: 'left_elbow' is not a torso joint")
add_test(NAME cli.track_kick_trunk_small
         COMMAND sfsat track ${cli_dir}/model_trunk_small ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_trunk_small_track --quiet)
set_tests_properties(cli.track_kick_trunk_small PROPERTIES
                     FIXTURES_REQUIRED "cli_model_trunk_small;cli_kick_track_small"
                     FIXTURES_SETUP cli_kick_trunk_small_track TIMEOUT 600)
add_test(NAME cli.eval_track_kick_trunk_small
         COMMAND sfsat eval track ${cli_dir}/kick_trunk_small_track ${cli_dir}/kick_track_small)
set_tests_properties(cli.eval_track_kick_trunk_small PROPERTIES
                     FIXTURES_REQUIRED cli_kick_trunk_small_track TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "chest RMS / max"
                     FAIL_REGULAR_EXPRESSION "lost frames +[1-9];joint rotation RMS +([3-9]|[1-9][0-9])")
add_test(NAME cli.track_rejects_unknown_option
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                 -o ${cli_dir}/none --set alignment.use_bakward=false)
set_tests_properties(cli.track_rejects_unknown_option PROPERTIES
                     FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
                     PASS_REGULAR_EXPRESSION "alignment.use_bakward: unknown option")
# A frame range in the wrong form is an error naming the flag (std::stoi once read
# "0-19" as frame 0 without a word).
add_test(NAME cli.track_rejects_bad_frame_range
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                 -o ${cli_dir}/none --frames 0-19)
set_tests_properties(cli.track_rejects_bad_frame_range PROPERTIES
                     PASS_REGULAR_EXPRESSION "--frames 0-19: expected FIRST:LAST, FIRST: or N")
add_test(NAME cli.eval_track_kick_small
         COMMAND sfsat eval track ${cli_dir}/kick_small_track ${cli_dir}/kick_track_small --plots)
set_tests_properties(cli.eval_track_kick_small PROPERTIES FIXTURES_REQUIRED cli_kick_small_track
                     TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "MPJPE mean / median / max +[0-9]\\.[0-9] /"
                     FAIL_REGULAR_EXPRESSION "lost frames +[1-9];joint rotation RMS +([3-9]|[1-9][0-9])")

# The representation floor beside the tracker's errors (default), and without it
# under the geodesic lost-limb rule; an unknown rule names the flag and the choices.
add_test(NAME cli.eval_track_kick_small_floor
         COMMAND sfsat eval track ${cli_dir}/kick_small_track ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_small_eval_floor.json)
set_tests_properties(cli.eval_track_kick_small_floor PROPERTIES FIXTURES_REQUIRED
                     cli_kick_small_track TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "MPJPE mean / median / max +[0-9.]+ / [0-9.]+ / [0-9.]+ +mm \\(14 roles; floor [0-9]\\.[0-9] /"
                     FAIL_REGULAR_EXPRESSION "[1-9][0-9]* frames not converged")
add_test(NAME cli.eval_track_kick_small_geodesic_rule
         COMMAND sfsat eval track ${cli_dir}/kick_small_track ${cli_dir}/kick_track_small
                 --lost-rule geodesic --no-floor -o ${cli_dir}/kick_small_eval_geodesic.json)
set_tests_properties(cli.eval_track_kick_small_geodesic_rule PROPERTIES FIXTURES_REQUIRED
                     cli_kick_small_track TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "lost-limb rule +geodesic"
                     FAIL_REGULAR_EXPRESSION "floor fit per frame;; floor ")
add_test(NAME cli.eval_track_rejects_unknown_lost_rule
         COMMAND sfsat eval track ${cli_dir}/kick_small_track ${cli_dir}/kick_track_small
                 --lost-rule swing -o ${cli_dir}/none.json)
set_tests_properties(cli.eval_track_rejects_unknown_lost_rule PROPERTIES
                     PASS_REGULAR_EXPRESSION "--lost-rule: swing not in \\{representable,geodesic\\}")

# Body shape by rigid SFS across time, end to end on a small turntable (8 cameras at
# 320x240, 12 frames): the model shape run, its scoring against gt/ (rotation RMS under
# 0.5 degrees), and bad input named in the error.
add_test(NAME cli.render_turntable_shape_small
         COMMAND sfsat render ci/turntable_small -o ${cli_dir}/turntable_shape_small --cameras 8
                 --size 320x240 --frames 12 --quiet)
set_tests_properties(cli.render_turntable_shape_small PROPERTIES
                     FIXTURES_SETUP cli_turntable_shape_small TIMEOUT 300)
add_test(NAME cli.model_shape_small
         COMMAND sfsat model shape ${cli_dir}/turntable_shape_small -o ${cli_dir}/shape_small
                 --voxel-mm 10)
set_tests_properties(cli.model_shape_small PROPERTIES FIXTURES_REQUIRED cli_turntable_shape_small
                     FIXTURES_SETUP cli_shape_small TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "model shape: wrote"
                     FAIL_REGULAR_EXPRESSION "warning:")
add_test(NAME cli.eval_shape_small
         COMMAND sfsat eval shape ${cli_dir}/shape_small ${cli_dir}/turntable_shape_small
                 -o ${cli_dir}/shape_small_eval)
set_tests_properties(cli.eval_shape_small PROPERTIES FIXTURES_REQUIRED cli_shape_small TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "rotation RMS / max +0\\.[0-4][0-9]* /")
add_test(NAME cli.model_shape_rejects_zero_voxel_size
         COMMAND sfsat model shape ${cli_dir}/turntable_shape_small -o ${cli_dir}/none
                 --voxel-mm 0)
set_tests_properties(cli.model_shape_rejects_zero_voxel_size PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_shape_small
                     PASS_REGULAR_EXPRESSION "--voxel-mm: expected a voxel size > 0, got 0")
add_test(NAME cli.model_shape_rejects_one_frame
         COMMAND sfsat model shape ${cli_dir}/turntable_shape_small -o ${cli_dir}/none
                 --frames 3:3)
set_tests_properties(cli.model_shape_rejects_one_frame PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_shape_small
                     PASS_REGULAR_EXPRESSION "needs at least 2 frames")
add_test(NAME cli.model_shape_rejects_frames_out_of_range
         COMMAND sfsat model shape ${cli_dir}/turntable_shape_small -o ${cli_dir}/none
                 --frames 0:40)
set_tests_properties(cli.model_shape_rejects_frames_out_of_range PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_shape_small
                     PASS_REGULAR_EXPRESSION "frame 12 is out of range \\(the sequence has 12 frames\\)")

# One joint by articulated SFS across time, end to end on a small exercise (8 cameras at
# 320x240, the first 20 frames of the right elbow exercise): the model joint run, its scoring
# against gt/ (the centre within 30 mm and the axis within 10 degrees at this resolution), and a
# turntable (the subject turns as a whole: no one-joint exercise), refused.
add_test(NAME cli.render_elbow_exercise_small
         COMMAND sfsat render calib_right_elbow -o ${cli_dir}/elbow_small --cameras 8
                 --size 320x240 --frames 20 --quiet)
set_tests_properties(cli.render_elbow_exercise_small PROPERTIES
                     FIXTURES_SETUP cli_elbow_small TIMEOUT 300)
add_test(NAME cli.model_joint_small
         COMMAND sfsat model joint ${cli_dir}/elbow_small --joint right_elbow
                 -o ${cli_dir}/elbow_small_joint)
set_tests_properties(cli.model_joint_small PROPERTIES FIXTURES_REQUIRED cli_elbow_small
                     FIXTURES_SETUP cli_elbow_small_joint TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "model joint: wrote")
add_test(NAME cli.eval_joint_small
         COMMAND sfsat eval joint ${cli_dir}/elbow_small_joint ${cli_dir}/elbow_small
                 -o ${cli_dir}/elbow_small_joint_eval)
set_tests_properties(cli.eval_joint_small PROPERTIES FIXTURES_REQUIRED cli_elbow_small_joint
                     TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "centre error +[12]?[0-9]\\.[0-9] +mm.*axis error +[0-9]\\.[0-9]+ +deg")
add_test(NAME cli.model_joint_rejects_a_still_limb
         COMMAND sfsat model joint ${cli_dir}/turntable_shape_small --joint right_elbow
                 -o ${cli_dir}/none)
set_tests_properties(cli.model_joint_rejects_a_still_limb PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_shape_small TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "right_elbow: the base turns by [0-9.]+ deg in frame [0-9]+ \\(a sway is at most 5 deg\\): the subject does not stand still")

# The whole model from images, end to end on a small subject (the modeling suite: eight
# exercises, the waist and the turntable, 8 cameras at 320x240): the build, its scoring
# against gt/ (limb joints within 25 mm, at least 95 % of the points away from part
# boundaries on their true part; measured 1.5-17 mm and 98.8 %), KICK tracked with it and
# scored (MPJPE under 30 mm, no lost frame; measured 18 mm, most of it the spine joint's
# 15 cm at this resolution), and a subject folder without its sequences.
add_test(NAME cli.render_modeling_small
         COMMAND sfsat render --suite modeling -o ${cli_dir}/subject_small --size 320x240 --quiet)
set_tests_properties(cli.render_modeling_small PROPERTIES FIXTURES_SETUP cli_subject_small
                     TIMEOUT 600)
add_test(NAME cli.model_build_small
         COMMAND sfsat model build ${cli_dir}/subject_small -o ${cli_dir}/subject_small_model)
set_tests_properties(cli.model_build_small PROPERTIES FIXTURES_REQUIRED cli_subject_small
                     FIXTURES_SETUP cli_subject_small_model TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "model build: wrote .*25 DOF")
add_test(NAME cli.eval_model_small
         COMMAND sfsat eval model ${cli_dir}/subject_small_model ${cli_dir}/subject_small
                 -o ${cli_dir}/subject_small_model_eval)
set_tests_properties(cli.eval_model_small PROPERTIES FIXTURES_REQUIRED cli_subject_small_model
                     TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "farther than 3 cm from a part boundary +9[5-9]\\.[0-9] %"
                     FAIL_REGULAR_EXPRESSION "(shoulder|elbow|hip|knee) centre error +([3-9][0-9]|2[5-9]|[0-9][0-9][0-9])")
add_test(NAME cli.track_kick_estimated_model_small
         COMMAND sfsat track ${cli_dir}/subject_small_model ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_small_estimated_track --quiet)
set_tests_properties(cli.track_kick_estimated_model_small PROPERTIES
                     FIXTURES_REQUIRED "cli_subject_small_model;cli_kick_track_small"
                     FIXTURES_SETUP cli_kick_small_estimated_track TIMEOUT 600)
add_test(NAME cli.eval_track_kick_estimated_model_small
         COMMAND sfsat eval track ${cli_dir}/kick_small_estimated_track ${cli_dir}/kick_track_small)
set_tests_properties(cli.eval_track_kick_estimated_model_small PROPERTIES
                     FIXTURES_REQUIRED cli_kick_small_estimated_track TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "MPJPE mean / median / max +[12]?[0-9]\\.[0-9] /"
                     FAIL_REGULAR_EXPRESSION "lost frames +[1-9]")
file(MAKE_DIRECTORY ${cli_dir}/empty_subject)
add_test(NAME cli.model_build_names_missing_sequences
         COMMAND sfsat model build ${cli_dir}/empty_subject -o ${cli_dir}/none)
set_tests_properties(cli.model_build_names_missing_sequences PROPERTIES
                     PASS_REGULAR_EXPRESSION "empty_subject: missing sequence\\(s\\) turntable, calib_left_shoulder, .*calib_waist")

# Hostile inputs through the CLI: each ends in a one-line error naming the path and
# exit code 1 (or, for text that is not UTF-8, in a complete output), never in an
# abort. The special files are made here, at configure time.
set(hostile_dir ${CMAKE_BINARY_DIR}/test_tmp/hostile)
file(MAKE_DIRECTORY ${hostile_dir})
file(CREATE_LINK loop_b ${hostile_dir}/loop_a SYMBOLIC)
file(CREATE_LINK loop_a ${hostile_dir}/loop_b SYMBOLIC)
foreach(kind loop_a /dev/zero ${hostile_dir})
  string(MAKE_C_IDENTIFIER "${kind}" kind_name)
  file(WRITE ${hostile_dir}/motion_${kind_name}.yaml
       "rig: {num_cameras: 2, width: 40, height: 30}\n"
       "motion: {type: keyframes, path: ${kind}}\nnum_frames: 2\n")
endforeach()
add_test(NAME cli.render_rejects_motion_symlink_loop
         COMMAND sfsat render ${hostile_dir}/motion_loop_a.yaml -o ${hostile_dir}/none --quiet)
set_tests_properties(cli.render_rejects_motion_symlink_loop PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat render: error: .*motion_loop_a.yaml: motion.path \\(line 2\\): script not usable: .*/loop_a: cannot access \\(Too many levels of symbolic links\\)")
add_test(NAME cli.render_rejects_motion_device
         COMMAND sfsat render ${hostile_dir}/motion__dev_zero.yaml -o ${hostile_dir}/none --quiet)
set_tests_properties(cli.render_rejects_motion_device PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat render: error: .*motion__dev_zero.yaml: motion.path \\(line 2\\): script not usable: /dev/zero: is a device, expected a regular file")
string(MAKE_C_IDENTIFIER "${hostile_dir}" hostile_dir_name)
add_test(NAME cli.render_rejects_motion_directory
         COMMAND sfsat render ${hostile_dir}/motion_${hostile_dir_name}.yaml -o ${hostile_dir}/none
                 --quiet)
set_tests_properties(cli.render_rejects_motion_directory PROPERTIES PASS_REGULAR_EXPRESSION
  "motion.path \\(line 2\\): script not usable: .*/hostile: is a directory, expected a file")
add_test(NAME cli.track_rejects_model_symlink_loop
         COMMAND sfsat track ${hostile_dir}/loop_a ${cli_dir}/kick_small -o ${hostile_dir}/none)
set_tests_properties(cli.track_rejects_model_symlink_loop PROPERTIES
  FIXTURES_REQUIRED cli_kick_small
  PASS_REGULAR_EXPRESSION "sfsat track: error: .*loop_a/model.json: cannot access \\(Too many levels of symbolic links\\)")
# Outputs are written as a whole and never into an input. A render interrupted at
# any moment leaves a target that every reader refuses as incomplete, and the
# re-run equals a clean render byte for byte (render_interrupted_rerun.cmake).
add_test(NAME cli.render_interrupted_then_rerun_is_byte_identical
         COMMAND ${CMAKE_COMMAND} -DSFSAT=$<TARGET_FILE:sfsat> -DDIR=${cli_dir}/interrupted
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupted_rerun.cmake)
set_tests_properties(cli.render_interrupted_then_rerun_is_byte_identical PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "equal the clean render")
add_test(NAME cli.model_oracle_refuses_output_into_its_sequence
         COMMAND sfsat model oracle ${cli_dir}/turntable_small --frame 0
                 -o ${cli_dir}/turntable_small)
set_tests_properties(cli.model_oracle_refuses_output_into_its_sequence PROPERTIES
                     FIXTURES_REQUIRED cli_turntable_small
                     PASS_REGULAR_EXPRESSION "sfsat model: error: .*turntable_small: the output is or lies inside the input .*turntable_small; write the output elsewhere")
add_test(NAME cli.track_refuses_output_into_its_sequence
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_track_small/track --quiet)
set_tests_properties(cli.track_refuses_output_into_its_sequence PROPERTIES
                     FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
                     PASS_REGULAR_EXPRESSION "sfsat track: error: .*kick_track_small/track: the output is or lies inside the input .*kick_track_small; write the output elsewhere")
add_test(NAME cli.eval_track_refuses_output_into_the_sequence
         COMMAND sfsat eval track ${cli_dir}/kick_trunk_small_track ${cli_dir}/kick_track_small
                 -o ${cli_dir}/kick_track_small/eval.json)
set_tests_properties(cli.eval_track_refuses_output_into_the_sequence PROPERTIES
                     FIXTURES_REQUIRED cli_kick_trunk_small_track
                     PASS_REGULAR_EXPRESSION "kick_track_small/eval.json: the output is or lies inside the input .*kick_track_small; write the output elsewhere")
# Suite scenario names become folders of the suite output: one that leaves it, and
# two scenarios of one name, are refused before anything is rendered.
foreach(name "../x" "/abs" "twin")
  string(MAKE_C_IDENTIFIER "${name}" name_id)
  file(WRITE ${hostile_dir}/named_${name_id}.yaml
       "name: \"${name}\"\nrig: {num_cameras: 2, width: 40, height: 30}\n"
       "motion: {type: keyframes, path: ${PROJECT_SOURCE_DIR}/scenarios/library/motions/kick.yaml}\n"
       "num_frames: 2\n")
endforeach()
file(WRITE ${hostile_dir}/escape_suite.yaml
     "name: escape\nmotions:\n  - named____x.yaml\n  - named__abs.yaml\n")
file(WRITE ${hostile_dir}/twin_suite.yaml
     "name: twins\nmotions:\n  - named_twin.yaml\n  - named_twin.yaml\n")
add_test(NAME cli.render_refuses_output_holding_its_scenario
         COMMAND sfsat render ${hostile_dir}/named_twin.yaml -o ${hostile_dir} --quiet)
set_tests_properties(cli.render_refuses_output_holding_its_scenario PROPERTIES
  PASS_REGULAR_EXPRESSION "sfsat render: error: .*/hostile: the output contains the input .*/hostile/named_twin.yaml; write the output elsewhere")
add_test(NAME cli.render_suite_rejects_escaping_scenario_name
         COMMAND sfsat render --suite ${hostile_dir}/escape_suite.yaml -o ${hostile_dir}/suite_out
                 --quiet)
set_tests_properties(cli.render_suite_rejects_escaping_scenario_name PROPERTIES
  PASS_REGULAR_EXPRESSION "sfsat render: error: .*escape_suite.yaml: .*named____x.yaml: field 'name': scenario name '../x': not a plain file name \\(contains a path separator\\)")
add_test(NAME cli.render_suite_rejects_duplicate_scenario_names
         COMMAND sfsat render --suite ${hostile_dir}/twin_suite.yaml -o ${hostile_dir}/suite_out
                 --quiet)
set_tests_properties(cli.render_suite_rejects_duplicate_scenario_names PROPERTIES
  PASS_REGULAR_EXPRESSION "sfsat render: error: .*twin_suite.yaml: two scenarios are named 'twin' \\(the second in .*named_twin.yaml\\); each renders into OUTPUT/<name>, so names must be unique")
# Bytes that are not UTF-8 in a scenario's name and description reach config.json
# and sequence.json as U+FFFD; the sequence is complete and reads back.
add_test(NAME cli.render_non_utf8_scenario
         COMMAND sfsat render ${CMAKE_CURRENT_SOURCE_DIR}/hostile/non_utf8_scenario.yaml
                 -o ${hostile_dir}/non_utf8 --quiet)
set_tests_properties(cli.render_non_utf8_scenario PROPERTIES FIXTURES_SETUP cli_non_utf8)
add_test(NAME cli.hull_non_utf8_scenario
         COMMAND sfsat hull ${hostile_dir}/non_utf8 --frame 1 -o ${hostile_dir}/non_utf8_hull)
set_tests_properties(cli.hull_non_utf8_scenario PROPERTIES FIXTURES_REQUIRED cli_non_utf8
                     PASS_REGULAR_EXPRESSION "hull: wrote")

# Input that would be silently accepted, or read as something else, is refused
# with a message naming the file and the field (or the flag).
file(WRITE ${hostile_dir}/twice_keys.yaml
     "rig: {num_cameras: 2, width: 40, height: 30}\nnum_frames: 2\n"
     "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\n")
add_test(NAME cli.render_rejects_a_key_given_twice
         COMMAND sfsat render ${hostile_dir}/twice_keys.yaml -o ${hostile_dir}/none --quiet)
set_tests_properties(cli.render_rejects_a_key_given_twice PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat render: error: .*twice_keys.yaml: line 4: key 'num_frames' is given twice \\(first at line 2\\)")
add_test(NAME cli.render_names_a_folder_given_as_scenario
         COMMAND sfsat render ${hostile_dir} -o ${hostile_dir}/none --quiet)
set_tests_properties(cli.render_names_a_folder_given_as_scenario PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat render: error: scenario '.*/hostile': is a directory, expected a YAML file or a library name")
file(WRITE ${hostile_dir}/looking_away.yaml
     "rig: {num_cameras: 2, width: 40, height: 30, target_in_world: [0, 0, 1000]}\n"
     "num_frames: 2\nmotion: {type: protocol, exercise: turntable}\n")
add_test(NAME cli.render_rejects_every_silhouette_empty
         COMMAND sfsat render ${hostile_dir}/looking_away.yaml -o ${hostile_dir}/looking_away
                 --quiet)
set_tests_properties(cli.render_rejects_every_silhouette_empty PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat render: error: looking_away: every rendered silhouette is empty \\(4 camera-frames\\): the subject is in no camera's view")
add_test(NAME cli.render_rejects_msaa_3
         COMMAND sfsat render ci/kick_small --msaa 3 -o ${hostile_dir}/none --quiet)
set_tests_properties(cli.render_rejects_msaa_3 PROPERTIES
                     PASS_REGULAR_EXPRESSION "--msaa: 3 not in {1,4}")
add_test(NAME cli.hull_rejects_negative_threads
         COMMAND sfsat hull ${hostile_dir}/none --threads -1 -o ${hostile_dir}/none_hull)
set_tests_properties(cli.hull_rejects_negative_threads PROPERTIES
                     PASS_REGULAR_EXPRESSION "--threads: Value -1 not in range 1 to 1024")
add_test(NAME cli.track_rejects_overlay_frames_out_of_range
         COMMAND sfsat track ${cli_dir}/model_small ${cli_dir}/kick_track_small
                 -o ${hostile_dir}/overlay_track --overlay-frames 0,999 --quiet)
set_tests_properties(cli.track_rejects_overlay_frames_out_of_range PROPERTIES
  FIXTURES_REQUIRED "cli_model_small;cli_kick_track_small"
  PASS_REGULAR_EXPRESSION "sfsat track: error: --overlay-frames: frame 999 is not tracked \\(the frames tracked are 0-[0-9]+\\)")
file(WRITE ${hostile_dir}/nan_config.yaml "alignment:\n  tau: .nan\n")
add_test(NAME cli.track_rejects_yaml_nan
         COMMAND sfsat track ${hostile_dir}/none ${hostile_dir}/none -o ${hostile_dir}/none_track
                 --config ${hostile_dir}/nan_config.yaml)
set_tests_properties(cli.track_rejects_yaml_nan PROPERTIES PASS_REGULAR_EXPRESSION
  "nan_config.yaml:2: 'alignment.tau': expected a finite number, got the non-finite .nan")
file(WRITE ${hostile_dir}/nan_init.csv "0,nan,0\n")
add_test(NAME cli.track_rejects_init_nan
         COMMAND sfsat track ${hostile_dir}/none ${hostile_dir}/none -o ${hostile_dir}/none_track
                 --init ${hostile_dir}/nan_init.csv)
set_tests_properties(cli.track_rejects_init_nan PROPERTIES PASS_REGULAR_EXPRESSION
  "nan_init.csv:1:2: the initial state holds a non-finite value 'nan'; expected a finite number")
# `sfsat avatar` writes its .glb whole: a folder as -o, and a write cut short
# (here by a file size limit, as a full disk would), are errors with exit code 1.
add_test(NAME cli.avatar_rejects_a_folder_output
         COMMAND sfsat avatar -o ${hostile_dir})
set_tests_properties(cli.avatar_rejects_a_folder_output PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat avatar: error: .*/hostile: is a directory, expected the path of the .glb file to write")
add_test(NAME cli.avatar_short_write_is_an_error
         COMMAND sh -c "trap '' XFSZ; ulimit -f 200; \"$0\" avatar -o \"$1\"; echo \"exit code $?\""
                 $<TARGET_FILE:sfsat> ${hostile_dir}/short_write.glb)
set_tests_properties(cli.avatar_short_write_is_an_error PROPERTIES PASS_REGULAR_EXPRESSION
  "sfsat avatar: error: .*short_write.glb: write failed \\(disk full\\?\\)\nexit code 1")
# A calibration that does not match the images (absurd distortion, a camera with
# the subject behind it) gives an empty hull: hull and track stop on it.
add_test(NAME cli.empty_hull_stops_hull_and_track
         COMMAND ${CMAKE_COMMAND} -DSFSAT=$<TARGET_FILE:sfsat> -DDIR=${hostile_dir}/calibration
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_calibration.cmake)
set_tests_properties(cli.empty_hull_stops_hull_and_track PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "an empty hull stops hull and track")
# Scores of states so absurd that the errors overflow: listed in eval.json as not
# computed, warned about under the table, exit code 1.
add_test(NAME cli.eval_track_names_metrics_it_cannot_compute
         COMMAND ${CMAKE_COMMAND} -DSFSAT=$<TARGET_FILE:sfsat> -DDIR=${hostile_dir}/absurd_states
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_track_absurd_states.cmake)
set_tests_properties(cli.eval_track_names_metrics_it_cannot_compute PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "eval.json lists [a-z_.]+ and more as not computed")

# The same with the body swaying by up to 1 degree, at the full 640x480 (8 cameras, 40
# frames): the base's sway is estimated, and the elbow comes back within the joint targets
# (centre within 10 mm, axis within 5 degrees).
add_test(NAME cli.render_elbow_exercise_sway
         COMMAND sfsat render calib_right_elbow_sway -o ${cli_dir}/elbow_sway --quiet)
set_tests_properties(cli.render_elbow_exercise_sway PROPERTIES
                     FIXTURES_SETUP cli_elbow_sway TIMEOUT 300)
add_test(NAME cli.model_joint_sway
         COMMAND sfsat model joint ${cli_dir}/elbow_sway --joint right_elbow
                 -o ${cli_dir}/elbow_sway_joint)
set_tests_properties(cli.model_joint_sway PROPERTIES FIXTURES_REQUIRED cli_elbow_sway
                     FIXTURES_SETUP cli_elbow_sway_joint TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "model joint: wrote")
add_test(NAME cli.eval_joint_sway
         COMMAND sfsat eval joint ${cli_dir}/elbow_sway_joint ${cli_dir}/elbow_sway)
set_tests_properties(cli.eval_joint_sway PROPERTIES FIXTURES_REQUIRED cli_elbow_sway_joint
                     TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "centre error +[0-9]\\.[0-9] +mm.*axis error +[0-4]\\.[0-9]+ +deg")
