# Unit tests of the runtime (and the message types it carries): every *_test.cpp here.
lookout_add_gtests(runtime LIBS lookout_runtime)
