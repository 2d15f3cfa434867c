# An interrupted render and its re-run (ctest helper):
#   cmake -DSFSAT=path/to/sfsat -DDIR=work/dir -P render_interrupted_rerun.cmake
# 1. A clean render of a tiny scenario is the reference.
# 2. A render killed part-way (a timeout) and one simulated by the staging folder
#    it leaves behind, with a truncated PNG: every command that reads a sequence
#    refuses the target and says it is incomplete.
# 3. Re-running the render gives the reference's files byte for byte (config.json
#    aside: it records run times) and leaves nothing beside the target.
# 4. Re-rendering fewer frames and cameras over an earlier, larger output leaves
#    none of its files; a folder that is not a render output (files without the
#    marker) is refused without --force, replaced with it.
set(render_args ci/kick_small --cameras 2 --size 40x30 --frames 3 --quiet)

include(${CMAKE_CURRENT_LIST_DIR}/run_sfsat.cmake)

function(render target)
  run_sfsat(out render ${render_args} -o ${target} ${ARGN})
  if(NOT out MATCHES "^0: ")
    message(FATAL_ERROR "sfsat render -o ${target} failed: ${out}")
  endif()
endfunction()

function(expect_refused pattern)
  run_sfsat(out ${ARGN})
  if(out MATCHES "^0: " OR NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "sfsat ${ARGN}: expected an error matching '${pattern}', got: ${out}")
  endif()
endfunction()

# Every reader of a sequence refuses an incomplete one, saying so.
function(expect_readers_refuse sequence)
  foreach(command "hull;${sequence};-o;${DIR}/unused_hull"
                  "eval;hull;${sequence}"
                  "model;oracle;${sequence};-o;${DIR}/unused_model"
                  "model;shape;${sequence};-o;${DIR}/unused_shape"
                  "model;joint;${sequence};--joint;right_elbow;-o;${DIR}/unused_joint"
                  "track;${DIR}/model;${sequence};-o;${DIR}/unused_track")
    expect_refused("incomplete" ${command})
  endforeach()
endfunction()

# Same files with the same bytes (compare_sequence_dirs.cmake, config.json aside),
# and nothing left beside dir.
function(expect_same_files reference dir)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSAME_A=${reference} -DSAME_B=${dir}
                          -P ${CMAKE_CURRENT_LIST_DIR}/compare_sequence_dirs.cmake
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${dir} differs from ${reference}: ${out}")
  endif()
  get_filename_component(parent "${dir}" DIRECTORY)
  get_filename_component(name "${dir}" NAME)
  file(GLOB leftovers "${parent}/${name}.*")
  if(leftovers)
    message(FATAL_ERROR "left beside ${dir}: ${leftovers}")
  endif()
endfunction()

file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
render(${DIR}/clean)
if(NOT EXISTS ${DIR}/clean/sfsat_output.json)
  message(FATAL_ERROR "the clean render ${DIR}/clean has no sfsat_output.json")
endif()
run_sfsat(out model oracle ${DIR}/clean -o ${DIR}/model)
if(NOT out MATCHES "^0: ")
  message(FATAL_ERROR "model oracle: ${out}")
endif()

# 2. A render killed after a second, when it has not finished by then (on a fast
# machine it may have) and has started writing (under load it may not have).
execute_process(COMMAND ${SFSAT} render ci/kick_small --size 640x480 --cameras 8 --quiet
                        -o ${DIR}/killed
                TIMEOUT 1 RESULT_VARIABLE killed_result OUTPUT_QUIET ERROR_QUIET)
file(GLOB killed_leftovers "${DIR}/killed.partial-*")
if(NOT killed_result EQUAL 0 AND killed_leftovers)
  if(IS_DIRECTORY ${DIR}/killed)
    message(FATAL_ERROR "a killed render left its target ${DIR}/killed")
  endif()
  expect_readers_refuse(${DIR}/killed)
  message(STATUS "a render killed part-way (${killed_result}) is refused as incomplete")
endif()

# The staging folder of an interrupted run, with a truncated PNG and a stale
# ground-truth file.
set(staging ${DIR}/rerun.partial-999999)
file(MAKE_DIRECTORY ${staging}/images/cam00 ${staging}/gt/labels/cam07)
file(WRITE ${staging}/images/cam00/000000.png "PNG truncated")
file(WRITE ${staging}/gt/labels/cam07/000005.png "stale")
expect_readers_refuse(${DIR}/rerun)
render(${DIR}/rerun)
expect_same_files(${DIR}/clean ${DIR}/rerun)

# 4. Fewer frames and cameras over a larger earlier output.
run_sfsat(out render ci/kick_small --cameras 3 --size 40x30 --frames 5 --quiet -o ${DIR}/shrink)
render(${DIR}/shrink)
expect_same_files(${DIR}/clean ${DIR}/shrink)

# A folder of files that is not a render output: refused as input to readers
# and as output without --force.
file(MAKE_DIRECTORY ${DIR}/foreign/images/cam00 ${DIR}/foreign/gt/depth/cam05)
file(WRITE ${DIR}/foreign/images/cam00/000000.png "PNG truncated")
file(WRITE ${DIR}/foreign/gt/depth/cam05/000009.png "stale")
expect_readers_refuse(${DIR}/foreign)
expect_refused("folder is not empty and is not an sfsat output .*pass --force to replace it"
               render ${render_args} -o ${DIR}/foreign)
render(${DIR}/foreign --force)
expect_same_files(${DIR}/clean ${DIR}/foreign)
message(STATUS "re-runs over interrupted, larger and foreign folders equal the clean render")
