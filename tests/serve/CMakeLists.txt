# Tests of `voxstore serve` (tools/serve/): a Beast client on loopback against servers started
# in-process on ephemeral ports, over small stores the tests ingest; and the RenderPool's fairness.
voxstore_test(serve_test serve_test.cc voxstore_tools nlohmann_json::nlohmann_json)
voxstore_test(render_pool_test render_pool_test.cc voxstore_tools)
