# The LAMMPS run of the paper's protocol (apps/report/lammps-protocol/): a
# tiny system through run.sh with the real `lmp`, checked against forcenet's
# own CompressionProtocol on the same start, and the report section's reader.
if(TARGET lammps-protocol AND TARGET forcenet_report_lib)
  forcenet_add_test(test_lammps_protocol SOURCES test_lammps_protocol.cpp
                    LIBS forcenet::dem forcenet_report_lib LABELS long)
  target_include_directories(test_lammps_protocol PRIVATE "${PROJECT_SOURCE_DIR}/tests/lammps")
  target_compile_definitions(test_lammps_protocol PRIVATE
    FORCENET_LMP="${FORCENET_LMP}"
    LAMMPS_PROTOCOL_TOOL="$<TARGET_FILE:lammps-protocol>"
    LAMMPS_PROTOCOL_RUN="${PROJECT_SOURCE_DIR}/apps/report/lammps-protocol/run.sh")
  add_dependencies(test_lammps_protocol lammps-protocol)
endif()

# Resuming such a run from its restart points (run.sh --resume): byte for
# byte the uninterrupted run.
if(TARGET lammps-protocol)
  forcenet_add_test(test_lammps_resume SOURCES test_lammps_resume.cpp LABELS long)
  target_include_directories(test_lammps_resume PRIVATE "${PROJECT_SOURCE_DIR}/tests/lammps")
  target_compile_definitions(test_lammps_resume PRIVATE
    FORCENET_LMP="${FORCENET_LMP}"
    LAMMPS_PROTOCOL_TOOL="$<TARGET_FILE:lammps-protocol>"
    LAMMPS_PROTOCOL_RUN="${PROJECT_SOURCE_DIR}/apps/report/lammps-protocol/run.sh")
  add_dependencies(test_lammps_resume lammps-protocol)
endif()
