//! The arm: follows accepted paths at its speed, refuses what the robot model refuses, halts
//! where it is, pushes objects, stops a guarded move on contact.

use std::f64::consts::PI;

use tightpack_workcell::hardware::{ForceGuard, MotionError, MotionStatus};
use tightpack_workcell::nalgebra::Vector3;
use tightpack_workcell::pose::top_down_pose;

use super::fixture::{FLOOR_Z, TARGET, down_at, empty_world, go_to, lay_soap, line_to};

#[test]
fn a_path_out_of_reach_is_rejected_with_a_reason() {
    let mut world = empty_world();
    // Yaw π: the arm's natural yaw on the x axis (joint 7 mid-range), so that the line runs
    // until the arm is stretched; at yaw 0 joint 7 starts 5° from its limit and stops it first.
    go_to(&mut world, top_down_pose(Vector3::new(0.6, 0.0, 0.2), PI));
    let before = world.tool_pose();
    // Slowly, so that no joint speed limit refuses the line before its end is out of reach.
    let far = top_down_pose(Vector3::new(1.6, 0.0, 0.2), PI);
    match world.move_cartesian(&[far], 0.01, None) {
        Err(MotionError::Rejected(reason)) => {
            assert!(reason.contains("segment to waypoint 0"), "{reason}");
            // The arm stretches out at 0.82 m, a fifth of the way: the edge of its reach.
            assert!(
                reason.contains("singularity at 21% of the path"),
                "{reason}"
            );
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
    world.step_for(0.5);
    assert_eq!(
        world.motion_status(),
        MotionStatus::Finished,
        "the last motion's status stays"
    );
    assert!((world.tool_pose().translation.vector - before.translation.vector).norm() < 1e-6);
}

#[test]
fn a_path_that_drives_the_arm_into_the_table_is_rejected() {
    let mut world = empty_world();
    go_to(&mut world, down_at(0.55, 0.0, 0.2));
    // Between the bins, straight down until the wrist would pass through the table top.
    match world.move_cartesian(&[down_at(0.55, 0.0, -0.16)], 0.05, None) {
        Err(MotionError::Rejected(reason)) => {
            assert!(
                reason.starts_with("segment to waypoint 0: link `iiwa_link_"),
                "{reason}"
            );
            assert!(reason.contains("hits the table at"), "{reason}");
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
}

#[test]
fn a_joint_target_outside_the_limits_is_rejected() {
    let mut world = empty_world();
    let mut q = world.joint_positions();
    q[0] = 3.5;
    match world.move_joints(&[q], 0.5) {
        Err(MotionError::Rejected(reason)) => {
            assert!(
                reason.contains("joint 1 = 3.500 rad is outside its limits"),
                "{reason}"
            )
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
}

#[test]
fn a_cartesian_move_runs_at_the_commanded_speed() {
    let mut world = empty_world();
    go_to(&mut world, down_at(0.5, 0.0, 0.30));
    let start = world.time();
    assert_eq!(
        line_to(&mut world, down_at(0.6, 0.0, 0.30), None),
        MotionStatus::Finished
    );
    let took = world.time() - start;
    assert!(
        (took - 1.0).abs() <= 0.02,
        "10 cm at 0.1 m/s took {took} s of world time"
    );
    let reached = world.tool_pose().translation.vector;
    assert!((reached - down_at(0.6, 0.0, 0.30).translation.vector).norm() < 1e-5);
}

#[test]
fn a_line_too_fast_for_a_joint_slows_down_instead_of_failing() {
    let mut world = empty_world();
    go_to(&mut world, down_at(0.45, 0.0, 0.30));
    let start = world.time();
    // 35 cm sideways at 1 m/s would turn joint 1 by ~0.66 rad in 0.35 s, beyond its 1.48 rad/s.
    let goal = down_at(0.45, -0.35, 0.30);
    world
        .move_cartesian(&[goal], 1.0, None)
        .expect("a fast line is slowed, not refused");
    assert_eq!(world.run_motion(30.0), MotionStatus::Finished);
    let took = world.time() - start;
    assert!(took > 1.2 * 0.35 / 1.0, "35 cm took only {took} s");
    let q_limit = world.robot().limits()[0].velocity;
    assert!(
        took >= 0.6 / q_limit,
        "joint 1 went faster than its limit: {took} s"
    );
    let reached = world.tool_pose().translation.vector;
    assert!((reached - goal.translation.vector).norm() < 1e-5);
}

#[test]
fn halting_stops_the_tool_where_it_is() {
    let mut world = empty_world();
    go_to(&mut world, down_at(0.45, 0.0, 0.30));
    world
        .move_cartesian(&[down_at(0.65, 0.0, 0.30)], 0.1, None)
        .expect("accepted");
    world.step_for(0.5);
    world.stop();
    let stopped_at = world.tool_pose().translation.vector;
    assert!(
        (stopped_at.x - 0.50).abs() < 0.002,
        "halted at x = {}",
        stopped_at.x
    );
    world.step_for(1.0);
    assert_eq!(
        world.motion_status(),
        MotionStatus::Failed(MotionError::Stopped)
    );
    assert!((world.tool_pose().translation.vector - stopped_at).norm() < 1e-6);
}

#[test]
fn a_push_moves_an_object() {
    let mut world = empty_world();
    let i = lay_soap(&mut world, TARGET.0, TARGET.1);
    let before = world.object_poses()[i].translation.vector;
    // The lip at mid-height, 2 cm behind the bar's -x end, then 6 cm along +x.
    let z = FLOOR_Z + 0.015;
    let x0 = TARGET.0 - 0.045 - 0.02;
    go_to(&mut world, down_at(x0, TARGET.1, z + 0.10));
    assert_eq!(
        line_to(&mut world, down_at(x0, TARGET.1, z), None),
        MotionStatus::Finished
    );
    assert_eq!(
        line_to(&mut world, down_at(x0 + 0.06, TARGET.1, z), None),
        MotionStatus::Finished
    );
    world.step_for(0.5);
    let after = world.object_poses()[i].translation.vector;
    // The cup travels 6 cm and meets the bar after 2 cm minus its radius (1 cm): about 5 cm.
    let moved = after.x - before.x;
    assert!((moved - 0.05).abs() < 0.006, "pushed {moved} m");
    assert!(
        (after.y - before.y).abs() < 0.01,
        "drifted {} m sideways",
        after.y - before.y
    );
}

#[test]
fn a_guarded_descent_stops_on_the_object() {
    let mut world = empty_world();
    lay_soap(&mut world, TARGET.0, TARGET.1);
    let top = FLOOR_Z + 0.03;
    go_to(&mut world, down_at(TARGET.0, TARGET.1, top + 0.05));
    let end = line_to(
        &mut world,
        down_at(TARGET.0, TARGET.1, top - 0.02),
        Some(ForceGuard { max_force: 5.0 }),
    );
    match end {
        MotionStatus::StoppedOnContact { fraction } => {
            // Contact at 5 cm of 7 cm, plus the millimetre or so the cup gives before 5 N.
            assert!((fraction - 5.0 / 7.0).abs() < 0.03, "stopped at {fraction}");
        }
        other => panic!("expected a stop on contact, got {other:?}"),
    }
    assert!(world.tool_force().z > 5.0 - 1e-6);
}
