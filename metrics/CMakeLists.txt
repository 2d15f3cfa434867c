sfsat_add_module(metrics DEPS sfsat_core)
