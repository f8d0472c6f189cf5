# The paper-reproduction tables (docs/paper.md): the scenario files are what
# tools/paper/make_scenarios.py writes, and the trends docs/paper.md claims
# hold on our runs of the scenario CLI.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  return()
endif()

add_test(NAME paper_scenarios_up_to_date
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/paper/make_scenarios.py --check)
set_tests_properties(paper_scenarios_up_to_date PROPERTIES LABELS "paper")

# Runs the CLI on the host; cross builds would need the emulator in front.
if(TARGET auvplan AND NOT CMAKE_CROSSCOMPILING)
  # The trends, and the generated blocks of docs/paper.md against a fresh run.
  add_test(NAME paper_tables_check
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/paper/paper_tables.py
            --auvplan $<TARGET_FILE:auvplan> --check --doc ${PROJECT_SOURCE_DIR}/docs/paper.md)
  set_tests_properties(paper_tables_check PROPERTIES LABELS "paper" TIMEOUT 600)
  add_test(NAME paper_replan_cells_doc
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/paper/replan_cells.py
            --auvplan $<TARGET_FILE:auvplan> --doc ${PROJECT_SOURCE_DIR}/docs/paper.md)
  set_tests_properties(paper_replan_cells_doc PROPERTIES LABELS "paper" TIMEOUT 300)
  add_test(NAME paper_tune_vs_paper_doc
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/paper/tune_vs_paper.py
            --auvplan $<TARGET_FILE:auvplan> --doc ${PROJECT_SOURCE_DIR}/docs/paper.md)
  set_tests_properties(paper_tune_vs_paper_doc PROPERTIES LABELS "paper" TIMEOUT 300)
endif()
