name: ""
robot_model_name: tiny_arm
robot_state:
  joint_state:
    name: [joint1, joint2, joint3, joint4, finger_joint]
    position: [0, 0, 0, 0, 0]
allowed_collision_matrix:
  entry_names: [base, link1]
  entry_values:
    - [false, true]
    - [true, false]
fixed_frame_transforms:
  - child_frame_id: world
    transform:
      translation: [0, 0, 0]
      rotation: [0, 0, 0, 1]
world:
  collision_objects:
    - id: table
      primitives:
        - type: box
          dimensions: [0.3, 0.6, 0.04]
      primitive_poses:
        - position: [0.45, 0, 0.2]
          orientation: [0, 0, 0, 1]
    - id: can
      pose:
        position: [0.1, 0.0, 0.0]
        orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]
      primitives:
        - type: cylinder
          dimensions: [0.12, 0.03]
        - type: sphere
          dimensions: [0.03]
      primitive_poses:
        - position: [0.3, 0, 0.3]
          orientation: [0, 0, 0, 1]
        - position: [0.3, 0, 0.39]
          orientation: [0, 0, 0, 1]
