mpsvv_study(flip_bucket_study SOURCES flip_bucket_test.cpp
  CASES modified_n8:quick modified_n12:quick original_n8:quick sensitivity_n8:quick sensitivity_long_n8:nightly jitter_scan_n8:nightly run_time_n8:nightly mutant_wall_beta:quick mutant_half_inflow:quick DefaultCaseTableMatchesTheCorrelations:quick
        modified_n10:nightly modified_n20:nightly modified_n40:nightly original_n20:nightly
        sweep_beta20_R025:nightly sweep_beta40_R025:nightly sweep_beta20_R040:nightly sweep_beta30_R040:nightly
        sweep_beta40_R040:nightly)
target_include_directories(flip_bucket_study PRIVATE ${CMAKE_SOURCE_DIR}/reference/flip_bucket)
