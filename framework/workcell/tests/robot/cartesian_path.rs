//! Cartesian straight lines: followed, singular, too fast, discontinuous, colliding.

use super::*;

/// The default scene's home: tool down, 0.53 m in front of the base.
const HOME_POSE: [f64; 7] = [0.0, 0.35, 0.0, -1.45, 0.0, 1.34, 0.0];

fn start_at(model: &RobotModel, pose: Isometry3<f64>) -> Vec<f64> {
    let home = [0.0, 0.6, 0.0, -1.4, 0.0, 1.1, 0.0];
    model
        .solve_ik(&IkTarget::Pose(pose), &home, &IkOptions::default())
        .unwrap()
        .joints
}

#[test]
fn line_through_full_stretch_is_reported_as_a_singularity() {
    // Radially outwards at z = 0.1, where the wrist is at shoulder height: the arm is fully
    // stretched when the tool is 0.82 m out, at 55% of this 0.6 -> 1.0 m line. Yaw pi is
    // the arm's natural yaw there (joint 7 near zero), so no joint limit interferes.
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.6, 0.0, 0.1), PI));
    let options = CartesianPathOptions {
        tool_speed: 0.01,
        ..Default::default()
    };
    let goal = top_down_pose(Vector3::new(1.0, 0.0, 0.1), PI);
    match model.cartesian_path(&start, &goal, &options).unwrap_err() {
        PathError::Singularity {
            at,
            manipulability,
            threshold,
        } => {
            assert!(at > 0.5 && at < 0.6, "at {at}");
            // Below the threshold, or IK stalled right after a sample below twice it.
            assert!(manipulability < 2.0 * threshold, "{manipulability}");
        }
        other => panic!("expected a singularity, got: {other}"),
    }
}

#[test]
fn radial_line_inside_the_annulus_is_fine() {
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.5, 0.0, 0.1), PI));
    let goal = top_down_pose(Vector3::new(0.7, 0.0, 0.1), PI);
    let path = model
        .cartesian_path(&start, &goal, &Default::default())
        .unwrap();
    assert!(path.min_manipulability > 0.05);
    assert!((path.times.last().unwrap() - 0.2 / 0.1).abs() < 1e-3);
    for (q, pose) in path.joints.iter().zip(&path.tool_poses) {
        let reached = model.base_from_tool(q).unwrap();
        assert!((reached.translation.vector - pose.translation.vector).norm() < 1e-4);
    }
}

#[test]
fn vertical_pick_descent_is_followed() {
    let model = iiwa();
    let above = top_down_pose(Vector3::new(0.55, 0.1, 0.3), 0.0);
    let start = start_at(&model, above);
    let path = model
        .cartesian_path(
            &start,
            &top_down_pose(Vector3::new(0.55, 0.1, 0.05), 0.0),
            &Default::default(),
        )
        .unwrap();
    // 25 cm in 5 mm steps (a 51st when IK left the start a hair above 0.3 m).
    assert!(
        (51..=52).contains(&path.joints.len()),
        "{}",
        path.joints.len()
    );
    let trajectory = path.trajectory();
    let middle = model
        .base_from_tool(&trajectory.sample(trajectory.duration() / 2.0))
        .unwrap();
    assert!((middle.translation.z - 0.175).abs() < 1e-3);
}

#[test]
fn too_fast_a_tool_exceeds_a_joint_velocity_limit() {
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.55, 0.1, 0.3), 0.0));
    let options = CartesianPathOptions {
        tool_speed: 5.0,
        ..Default::default()
    };
    let error = model
        .cartesian_path(
            &start,
            &top_down_pose(Vector3::new(0.55, -0.3, 0.3), 0.0),
            &options,
        )
        .unwrap_err();
    assert!(
        matches!(error, PathError::JointVelocityLimit { .. }),
        "{error}"
    );
}

#[test]
fn a_joint_step_above_the_allowed_jump_is_an_ik_discontinuity() {
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.55, 0.1, 0.3), 0.0));
    let goal = top_down_pose(Vector3::new(0.55, 0.1, 0.05), 0.0);
    let options = CartesianPathOptions {
        max_joint_step: 1e-3,
        ..Default::default()
    };
    match model.cartesian_path(&start, &goal, &options).unwrap_err() {
        PathError::JointJump {
            at, jump, max_jump, ..
        } => {
            assert!((at - 1.0 / 50.0).abs() < 0.005, "at {at}");
            assert!(jump > max_jump);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn zero_step_is_an_invalid_option_not_an_endless_loop() {
    let model = iiwa();
    let options = CartesianPathOptions {
        max_translation_step: 0.0,
        ..Default::default()
    };
    let goal = top_down_pose(Vector3::new(0.55, 0.1, 0.05), 0.0);
    let error = model
        .cartesian_path(&HOME_POSE, &goal, &options)
        .unwrap_err();
    assert_eq!(
        error.to_string(),
        "option `max_translation_step` must be finite and positive, got 0"
    );
}

#[test]
fn line_out_of_reach_is_rejected_before_the_arm_stretches() {
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.6, 0.0, 0.2), 0.0));
    let error = model
        .cartesian_path(
            &start,
            &top_down_pose(Vector3::new(1.3, 0.0, 0.2), 0.0),
            &Default::default(),
        )
        .unwrap_err();
    // At the default 0.1 m/s, joint 4 runs out of speed as the elbow straightens, before the
    // singularity itself (0.82 m out, 0.31 of the way).
    assert!(
        matches!(error, PathError::JointVelocityLimit { .. }),
        "{error}"
    );
    assert!(error.at().unwrap() < 0.31, "{error}");
}

#[test]
fn descent_into_a_box_is_a_collision() {
    let model = iiwa();
    let checker = ArmCollisionChecker::new(&model);
    let start = start_at(&model, top_down_pose(Vector3::new(0.55, 0.1, 0.3), 0.0));
    let path = model
        .cartesian_path(
            &start,
            &top_down_pose(Vector3::new(0.55, 0.1, 0.05), 0.0),
            &Default::default(),
        )
        .unwrap();
    let block = Obstacle::axis_aligned(Point3::new(0.45, 0.0, 0.0), Point3::new(0.65, 0.2, 0.1));
    let error = path
        .check_collisions(&checker, &[block], &CollisionOptions::default())
        .unwrap_err();
    match error {
        PathError::Collision { at, collision } => {
            assert_eq!(collision.link, "suction_tool");
            assert_eq!(collision.with, Contact::Obstacle(0));
            // The cup's lip enters the box top (z = 0.1) after 0.2 of 0.25 m.
            assert!((at - 0.8).abs() < 0.03, "at {at}");
        }
        other => panic!("{other}"),
    }
    assert!(
        path.check_collisions(&checker, &[], &CollisionOptions::default())
            .is_ok()
    );
}

#[test]
fn line_that_folds_the_elbow_past_its_limit_names_the_joint() {
    // Top-down at z = 0.1 from 0.5 m towards the base: the elbow folds as the tool comes in
    // and reaches joint 4's -120° limit at about 0.41 m, where the line leaves the arm.
    let model = iiwa();
    let start = start_at(&model, top_down_pose(Vector3::new(0.5, 0.0, 0.1), PI));
    let goal = top_down_pose(Vector3::new(0.1, 0.0, 0.1), PI);
    let error = model
        .cartesian_path(&start, &goal, &CartesianPathOptions::default())
        .unwrap_err();
    match &error {
        PathError::JointLimit { at, joint, limit } => {
            assert!(*at > 0.15 && *at < 0.3, "at {at}");
            assert_eq!(joint, "iiwa_joint_4");
            assert!((limit.to_degrees() + 120.0).abs() < 1e-3, "{limit}");
        }
        other => panic!("expected the elbow's limit, got: {other}"),
    }
    assert_eq!(
        error.to_string(),
        "joint `iiwa_joint_4` is at its limit (-120.0°) at 22% of the path"
    );
}
