description: An optimiser alone on a built-in test function (the method of an experiment without one)
plugin: bbo
