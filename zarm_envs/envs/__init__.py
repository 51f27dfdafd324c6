"""Concrete envs: wiring of one robot, the tasks and a scene. No logic lives here."""
