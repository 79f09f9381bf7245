# tests/hil: the CAN contract (hil/cabsusp.dbc, hil/codec, hil/candump).
set(HIL_PY "${CABSUSP_VENV}/bin/python")

add_cmocka_test(hil_cs_frames SOURCES test_cs_frames.c LIBS cabsusp_codec cabsusp_fw)
target_compile_options(hil_cs_frames PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
add_cmocka_test(hil_candump SOURCES test_candump.c LIBS cabsusp_candump)
target_compile_options(hil_candump PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# The C side of the cross-checks with cantools, python-can and can-utils.
add_executable(hil_codec_tool codec_tool.c)
target_link_libraries(hil_codec_tool PRIVATE cabsusp_candump cabsusp_codec)
target_compile_definitions(hil_codec_tool PRIVATE _DEFAULT_SOURCE)
target_compile_options(hil_codec_tool PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# The committed generated codec is what cantools makes of the DBC today.
add_test(NAME hil_codec_fresh
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${HIL_PY} -DSRC=${PROJECT_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/codec_fresh
                 -P ${PROJECT_SOURCE_DIR}/hil/codec/check_fresh.cmake)

# cantools / python-can agree with the C codec, the C receiver accepts cantools' frames.
add_test(NAME hil_contract_py
         COMMAND ${HIL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_contract.py
                 --tool $<TARGET_FILE:hil_codec_tool>
                 --dbc ${PROJECT_SOURCE_DIR}/hil/cabsusp.dbc
                 --python ${HIL_PY}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/contract_py)

# can-utils' log2asc converts a log written by the C writer.
add_test(NAME hil_log2asc
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_log2asc.sh $<TARGET_FILE:hil_codec_tool>
                 ${CMAKE_CURRENT_BINARY_DIR}/log2asc)
