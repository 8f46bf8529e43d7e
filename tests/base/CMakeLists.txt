lamina_add_test(NAME base_log_test SOURCES log_test.cpp LIBS lamina_base)
lamina_add_test(NAME base_json_test SOURCES json_test.cpp LIBS lamina_base)
