# Tests of the evaluation tools' libraries (tools/eval/).
if(TARGET lookout_search_eval)
  lookout_add_gtests(eval LIBS lookout_search_eval)
endif()
