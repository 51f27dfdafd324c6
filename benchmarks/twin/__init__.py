"""The Z-Arm S622 twin: speed (IK included), tracking, grasp basin, Push geometry."""
