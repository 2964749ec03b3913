# The authors' PrediKCS parameters for the Fetch (names of their launch files; values from
# /work/shared/notes/original-implementation.md), loaded into the node's private namespace.
# Joint order and names are theirs (joint{i}_*, i from 0). Position limits may only narrow the
# URDF's, up to 1e-3 rad of rounding (their shoulder_lift 1.51844 against the URDF's 1.518 is
# taken as the URDF's); their wrist_flex 2.18166 is 0.02 rad wider than the URDF's 2.16 and would
# be refused, so the URDF's value stands here. Continuous joints have none.
planning_root_link: torso_lift_link
planning_tip_link: gripper_link
number_of_joints: 7
joint0_name: shoulder_pan_joint
joint1_name: shoulder_lift_joint
joint2_name: upperarm_roll_joint
joint3_name: elbow_flex_joint
joint4_name: forearm_roll_joint
joint5_name: wrist_flex_joint
joint6_name: wrist_roll_joint
joint0_pos_up_limit: 1.6057
joint0_pos_down_limit: -1.6057
joint1_pos_up_limit: 1.51844
joint1_pos_down_limit: -1.22173
joint3_pos_up_limit: 2.25147
joint3_pos_down_limit: -2.25147
joint5_pos_up_limit: 2.16
joint5_pos_down_limit: -2.16
joint0_vel_limit: 0.7
joint1_vel_limit: 0.7
joint2_vel_limit: 0.8
joint3_vel_limit: 0.8
joint4_vel_limit: 0.8
joint5_vel_limit: 1.3
joint6_vel_limit: 1.3
voo_spec:
  uniform_sample_prob: 0.5
  tau: 30
  sample_rollouts: 7
  rollout_steps: 12
  delta_t: 1.0
  temporal_discount: 0.95
reward_params:
  distance: -50.0
  manipulability: 5.0
  limits: -0.5
user_model: goal
num_goals: 2
# Two grasp poses as joint vectors (the library's FK turns them into goal poses).
goal_1: [0.3, -0.6, 0.0, 1.4, 0.0, 0.8, 0.0]
goal_2: [-0.3, -0.6, 0.0, 1.4, 0.0, 0.8, 0.0]
