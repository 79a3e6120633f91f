description: Code-as-Policies — the program's plan as written, one evaluation, no feedback
plugin: cap
