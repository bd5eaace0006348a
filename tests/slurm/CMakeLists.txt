# The scheduler path end to end: a throw-away single-node Slurm runs a small sweep as 4 shards
# and the dependent merge job; the merged run must equal the unsharded one (scripts/slurm/
# selftest.sh). Skipped (exit 77, one line why) only where the daemons cannot start here.
if(TARGET rmpbench)
  add_test(NAME slurm_selftest
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm/selftest.sh $<TARGET_FILE:rmpbench>
            ${PROJECT_SOURCE_DIR}/experiments/sweep_small.json)
  set_tests_properties(slurm_selftest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
endif()
# The same without Slurm (runs everywhere): shards, merge, refusals, plot_sweep.py.
if(TARGET rmpbench)
  add_test(NAME shard_merge_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shard_merge_cli.sh $<TARGET_FILE:rmpbench>
            ${PROJECT_SOURCE_DIR}/experiments/sweep_small.json)
endif()
# submit.sh with a fake sbatch (runs everywhere): a refused submission leaves nothing it made.
if(TARGET rmpbench)
  add_test(NAME slurm_submit_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/submit_cli.sh $<TARGET_FILE:rmpbench>
            ${PROJECT_SOURCE_DIR}/experiments/sweep_small.json)
endif()
