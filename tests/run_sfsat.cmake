# run_sfsat(OUT_VAR ARGS...) for the CLI test scripts: runs ${SFSAT} ARGS and
# sets OUT_VAR to "<exit code>: <stdout and stderr>".
function(run_sfsat out_var)
  execute_process(COMMAND ${SFSAT} ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out
                  ERROR_VARIABLE out)
  set(${out_var} "${result}: ${out}" PARENT_SCOPE)
endfunction()
