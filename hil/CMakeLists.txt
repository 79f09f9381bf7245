# hil/: the CAN contract. cabsusp.dbc is the source of truth; codec/generated/ is its
# cantools C codec (committed; tests/hil checks it is fresh), codec/cs_frames.[ch] the
# hand-written layer (counter, CRC, scaling, receiver), candump/ the log format.
set(CABSUSP_VENV "${PROJECT_SOURCE_DIR}/build/venv" CACHE PATH
    "Python virtual environment with the pinned cantools and python-can")

# The generated codec compiles cleanly under the full warning set today (cantools 45.1.0);
# if a future cantools does not, relax warnings on codec/generated/cabsusp.c only with
# set_source_files_properties(... COMPILE_OPTIONS ...), never on cs_frames.c.
add_library(cabsusp_codec STATIC
  codec/cs_frames.c
  codec/generated/cabsusp.c
)
target_include_directories(cabsusp_codec
  PUBLIC codec codec/generated ${PROJECT_SOURCE_DIR}/firmware/include)
target_link_libraries(cabsusp_codec PUBLIC cabsusp_hal)
target_compile_options(cabsusp_codec PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

add_library(cabsusp_candump STATIC candump/cs_candump.c)
target_include_directories(cabsusp_candump PUBLIC candump)
target_link_libraries(cabsusp_candump PUBLIC cabsusp_codec)
target_compile_options(cabsusp_candump PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
