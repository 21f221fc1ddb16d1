# End-to-end tests of the command line and the pipeline: they run build/a4d as a user would.
add_library(a4d_cli_runner STATIC cli_runner.cpp)
target_include_directories(a4d_cli_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(a4d_cli_runner PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(a4d_cli_runner a4d)

a4d_test(process_test LONG TIMEOUT 900
  LIBS attention4d::pipeline attention4d::recordings a4d_cli_runner ZLIB::ZLIB nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_videoio)
target_compile_definitions(process_test PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(process_test a4d)
a4d_test(synth_test LONG TIMEOUT 900 LIBS attention4d::pipeline attention4d::recordings a4d_cli_runner nlohmann_json::nlohmann_json)
a4d_test(pupil_player_test LONG TIMEOUT 900
  LIBS attention4d::pipeline attention4d::recordings a4d_cli_runner nlohmann_json::nlohmann_json opencv_core opencv_videoio)
a4d_test(recording_variants_test LONG TIMEOUT 600 LIBS attention4d::recordings a4d_cli_runner nlohmann_json::nlohmann_json)
a4d_test(study_test LONG TIMEOUT 600
  LIBS attention4d::pipeline a4d_cli_runner nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)

# The study's Snakemake workflow and sbatch --array script on a real one-node Slurm started by the
# test itself (as root: exit 77 skips it elsewhere, saying why), each compared with a local run.
add_test(NAME StudyOnSlurm.SnakemakeAndArrayEqualTheLocalRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_on_slurm.sh $<TARGET_FILE:a4d> ${PROJECT_SOURCE_DIR})
set_tests_properties(StudyOnSlurm.SnakemakeAndArrayEqualTheLocalRun PROPERTIES TIMEOUT 900 COST 100 SKIP_RETURN_CODE 77)
# report.html in Debian's Chromium (tests/tools/report_in_browser.mjs through puppeteer-core).
a4d_test(report_test LONG TIMEOUT 600 LIBS attention4d::pipeline a4d_cli_runner nlohmann_json::nlohmann_json)
# Two wearers in one world: a4d synth's two-wearers study through a4d study and a4d eval --joint.
a4d_test(two_wearers_test LONG TIMEOUT 600 LIBS attention4d::pipeline a4d_cli_runner nlohmann_json::nlohmann_json)
