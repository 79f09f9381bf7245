# SPDX-License-Identifier: Apache-2.0
# cabsusp-ctl: its command-line contract, its law output against an independent
# double-precision model, and the committed golden-vector inputs being current.
find_program(PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(VECTORS ${PROJECT_SOURCE_DIR}/tests/vectors)

add_test(NAME ctl_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ctl_cli_test.sh $<TARGET_FILE:cabsusp-ctl>)

foreach(run "off;50000;100" "on;50000;100" "sa;50000;100" "sa;90000;100" "nj;50000;10"
            "nj;50000;100" "nj;90000;1000" "hsac;50000;100")
  list(GET run 0 mode)
  list(GET run 1 bsky)
  list(GET run 2 vo)
  add_test(NAME ctl_reference_${mode}_${bsky}_${vo}
           COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ctl_reference.py
                   $<TARGET_FILE:cabsusp-ctl> ${VECTORS}/law_road.csv ${mode} ${bsky} ${vo})
endforeach()

add_test(NAME vectors_fresh
         COMMAND sh -c "d=$(mktemp -d) && ${PYTHON3} ${VECTORS}/make_vectors.py $d && cmp $d/law_road.csv ${VECTORS}/law_road.csv && cmp $d/adc_road.csv ${VECTORS}/adc_road.csv; s=$?; rm -rf $d; exit $s")

# tools/vcanvm's parts that need no VM (tools/vcanvm_lib/): the console parser and verdict,
# the module load order, the cpio writer. Python unittest, standard library only; label
# tools (not matched by -L vm), a few seconds.
foreach(part console modules cpio)
  add_test(NAME vcanvm_${part} COMMAND ${PYTHON3} -B -m unittest -v test_vcanvm_${part}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(vcanvm_${part} PROPERTIES LABELS tools TIMEOUT 60
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools;PYTHONDONTWRITEBYTECODE=1")
endforeach()
