# agent/data: D_env and D_model.
m3po_add_test(agent_data_test SOURCES episode_store_test.cc branch_store_test.cc collection_record_test.cc LIBS m3po_agent_data)
