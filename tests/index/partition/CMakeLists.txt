# Tests of index/partition: span-space striping (§4.4.1) and the partitioned store layout.
voxstore_test(span_space_striping_test span_space_striping_test.cc voxstore_index)
voxstore_test(partition_layout_test partition_layout_test.cc voxstore_index)
voxstore_test(partitioned_ingest_test partitioned_ingest_test.cc voxstore_index)
