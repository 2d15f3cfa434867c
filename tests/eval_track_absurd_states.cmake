# Scores that cannot be computed (ctest helper):
#   cmake -DSFSAT=path/to/sfsat -DDIR=work/dir -P eval_track_absurd_states.cmake
# A tiny sequence is rendered and tracked with its oracle model; a copy of the
# track output has every fractional number of state.csv and joint_positions.csv and every
# translation of part_motions.csv replaced by 1e300.
# `sfsat eval track` on the copy writes eval.json with "metrics_not_computed",
# warns under its table and exits with 1; on the original it lists none and exits 0.
include(${CMAKE_CURRENT_LIST_DIR}/run_sfsat.cmake)

function(expect_exit code pattern)
  run_sfsat(out ${ARGN})
  if(NOT out MATCHES "^${code}: " OR NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "sfsat ${ARGN}: expected exit code ${code} and '${pattern}', got: ${out}")
  endif()
endfunction()

file(REMOVE_RECURSE ${DIR})
expect_exit(0 "" render ci/kick_small --cameras 4 --size 80x60 --frames 2 -o ${DIR}/seq --quiet)
expect_exit(0 "" model oracle ${DIR}/seq --frame 0 -o ${DIR}/model)
expect_exit(0 "" track ${DIR}/model ${DIR}/seq -o ${DIR}/track --quiet)
file(COPY ${DIR}/track/ DESTINATION ${DIR}/absurd)
foreach(name state.csv joint_positions.csv)
  file(READ ${DIR}/track/${name} text)
  string(REGEX REPLACE "-?[0-9]+\\.[0-9]+(e[-+]?[0-9]+)?" "1e300" text "${text}")
  file(WRITE ${DIR}/absurd/${name} "${text}")
endforeach()
# In part_motions.csv the translations only: the rotations stay unit quaternions.
file(READ ${DIR}/track/part_motions.csv text)
string(REGEX REPLACE "\n([0-9]+,[a-z_]+,[^,]+,[^,]+,[^,]+,[^,]+,)[^,\n]+,[^,\n]+,[^,\n]+"
       "\n\\11e300,1e300,1e300" text "${text}")
file(WRITE ${DIR}/absurd/part_motions.csv "${text}")

expect_exit(0 "MPJPE" eval track ${DIR}/track ${DIR}/seq -o ${DIR}/track_eval.json)
file(READ ${DIR}/track_eval.json json)
string(JSON listed GET "${json}" metrics_not_computed)
if(NOT listed STREQUAL "[]")
  message(FATAL_ERROR "a clean track lists metrics not computed: ${listed}")
endif()

# The table shows what cannot be computed as n/a, never as 0.0.
expect_exit(1 "MPJPE mean / median / max +n/a / n/a / n/a"
            eval track ${DIR}/absurd ${DIR}/seq -o ${DIR}/absurd_table.json)
expect_exit(1 "warning: dof\\.torso_t_x\\.error_rms_mm cannot be computed \\(not a finite number; null in [^)]*absurd_eval.json\\).*sfsat eval: error: track: [0-9]+ metric\\(s\\) cannot be computed"
            eval track ${DIR}/absurd ${DIR}/seq -o ${DIR}/absurd_eval.json)
file(READ ${DIR}/absurd_eval.json json)
string(JSON first GET "${json}" metrics_not_computed 0)
message(STATUS "eval.json lists ${first} and more as not computed")
