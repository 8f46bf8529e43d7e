lamina_add_test(NAME base_log_test SOURCES log_test.cpp LIBS lamina_base)
