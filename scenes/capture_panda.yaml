# capture_static with the second shipped arm: a 7-DOF collaborative lab arm with the Franka
# Emika Panda's published kinematics (joint ranges and rates included) and zerog's own meshes
# (arm/models/panda, written by scripts/make_panda_arm.py), each collision element a convex hull
# of its mesh. It stands on a pedestal (not drawn) 0.95 m from the target, facing it; its reach,
# 0.99 m from the shoulder, is two thirds of space_arm7's. The initial pose is the one
# `zerog arm check scenes/capture_panda.yaml` suggests: the tool at the stand-off in front of the
# handle bar, the wrist (joint 6) bent to 210.6 deg of its 215 to point the hand sideways.
extends: capture_static.yaml
name: capture_panda
arm:
  urdf: ../arm/models/panda/panda.urdf
  base_position_m: [0.95, 0.0, 0.40]
  base_rpy_deg: [0.0, 0.0, 180.0]
  initial_joints_deg: [0.0, 7.0, 0.0, -113.6, 0.0, 210.6, 45.0]
