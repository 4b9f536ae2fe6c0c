# Suites are named PolicyMlp*: select them with `ctest -R Policy` (ctest -R is case-sensitive).
uabs_add_test(test_policy
  SOURCES test_mlp.cpp test_mlp_derivatives.cpp test_mlp_alloc.cpp
  LIBS uabs_policy)
