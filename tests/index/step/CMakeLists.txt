# Tests of index/step: the ingest pipeline and the time-step reader.
voxstore_test(time_step_ingest_test time_step_ingest_test.cc voxstore_index)
voxstore_test(step_box_source_test step_box_source_test.cc voxstore_index)
voxstore_test(ingest_failure_test ingest_failure_test.cc voxstore_index)
voxstore_test(step_histogram_test step_histogram_test.cc voxstore_index)
voxstore_test(gradient_ranges_test gradient_ranges_test.cc voxstore_index)
