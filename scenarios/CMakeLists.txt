sfsat_add_module(scenarios DEPS sfsat_core)
