workspace_parameters:
  header:
    frame_id: ""
  min_corner: [-1, -1, -1]
  max_corner: [1, 1, 1]
planner_id: RRTConnectkConfigDefault
group_name: arm
num_planning_attempts: 2
allowed_planning_time: 60
max_velocity_scaling_factor: 0
max_acceleration_scaling_factor: 0
start_state:
  joint_state:
    name: [joint1, joint2, joint3, joint4, finger_joint]
    position: [1.2, -0.3, 0.0, 0.2, 0.0]
  multi_dof_joint_state:
    joint_names: [virtual_joint]
    transforms: [{translation: [0, 0, 0], rotation: [0, 0, 0, 1]}]
    twist: []
    wrench: []
goal_constraints:
  - joint_constraints:
      - joint_name: joint1
        position: -1.2
      - joint_name: joint2
        position: 0.4
      - position: 0.05
        joint_name: joint3
      - joint_name: joint4
        position: -0.5
