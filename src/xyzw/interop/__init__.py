"""Values meeting other code: display, the expression language, sympy, engine conventions, frame graphs and
the testing helpers."""
