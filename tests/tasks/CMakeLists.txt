# The task files' kinds; the settings around a file come from the runner's toy preset.
uabs_add_test(test_tasks SOURCES test_task_files.cpp test_fleet_tasks.cpp LIBS uabs_tasks uabs_runner LABELS unit)
