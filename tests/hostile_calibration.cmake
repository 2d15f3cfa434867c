# A calibration that cannot match the images (ctest helper):
#   cmake -DSFSAT=path/to/sfsat -DDIR=work/dir -P hostile_calibration.cmake
# A tiny sequence is rendered and copied twice, once with every camera's
# distortion set to 1e30 and once with the first camera moved so that the subject
# is behind it. On each copy `sfsat hull` and `sfsat track` (with the oracle model
# of the clean render) fail with exit code 1 and say the visual hull is empty.
set(render_args ci/kick_small --cameras 4 --size 80x60 --frames 2 --quiet)

include(${CMAKE_CURRENT_LIST_DIR}/run_sfsat.cmake)

function(expect_ok)
  run_sfsat(out ${ARGN})
  if(NOT out MATCHES "^0: ")
    message(FATAL_ERROR "sfsat ${ARGN} failed: ${out}")
  endif()
endfunction()

function(expect_error pattern)
  run_sfsat(out ${ARGN})
  if(NOT out MATCHES "^1: " OR NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "sfsat ${ARGN}: expected exit code 1 and '${pattern}', got: ${out}")
  endif()
  message(STATUS "sfsat ${ARGN}: ${out}")
endfunction()

file(REMOVE_RECURSE ${DIR})
expect_ok(render ${render_args} -o ${DIR}/clean)
expect_ok(model oracle ${DIR}/clean --frame 0 -o ${DIR}/model)

# A copy of the clean sequence whose calibration file `name` has every match of
# `regex` replaced by `replacement`.
function(copy_with_calibration copy name regex replacement)
  file(COPY ${DIR}/clean/ DESTINATION ${DIR}/${copy})
  file(READ ${DIR}/clean/${name} text)
  string(REGEX REPLACE "${regex}" "${replacement}" edited "${text}")
  if(edited STREQUAL text)
    message(FATAL_ERROR "${name}: '${regex}' matches nothing")
  endif()
  file(WRITE ${DIR}/${copy}/${name} "${edited}")
endfunction()

copy_with_calibration(distortion intri.yml "(dist_[^:]+: !!opencv-matrix[^[]+\\[)[^]]+"
                      "\\11.e+30, 1.e+30, 0., 0., 1.e+30")
# T_cam00 = [0, 0, -5]: the world origin (the subject) 5 m behind the camera.
copy_with_calibration(behind extri.yml "(T_cam00: !!opencv-matrix[^[]+\\[)[^]]+"
                      "\\10., 0., -5.")

set(empty "the visual hull is empty \\(0 occupied voxels\\): the silhouettes of the 4 cameras have no common point")
foreach(copy distortion behind)
  expect_error("sfsat hull: error: .*/${copy}: frame 0: ${empty}"
               hull ${DIR}/${copy} --frame 0 -o ${DIR}/${copy}_hull)
  expect_error("sfsat track: error: frame 0: ${empty}"
               track ${DIR}/model ${DIR}/${copy} -o ${DIR}/${copy}_track --quiet)
  if(EXISTS ${DIR}/${copy}_hull OR EXISTS ${DIR}/${copy}_track)
    message(FATAL_ERROR "${copy}: a failed command left its output folder")
  endif()
endforeach()
message(STATUS "an empty hull stops hull and track")
