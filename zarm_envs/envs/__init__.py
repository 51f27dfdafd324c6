"""Concrete envs: one class per robot, a spec table of its task setups (`tabletop_env.TaskSetup`)."""
