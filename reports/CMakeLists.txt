sfsat_add_module(reports DEPS sfsat_core sfsat_metrics)
