//! The arm and suction steps of a pick, for a [`MotionSequence`]: approach, a guarded descent
//! along the face normal that must end on contact, vacuum on, the attachment check, and a lift
//! that fails if the object falls off.
//!
//! [`planned_pick_steps`] reaches the approach pose in joint space (IK near the current joints,
//! then the transit planner): a straight Cartesian line from wherever the arm happens to be
//! (home, or low over the pile after a failed pick) to a pose above another object sweeps the
//! arm through joint space along a path the robot model often cannot follow, although every
//! approach pose of the pile is reachable on its own.
//!
//! [`MotionSequence`]: tightpack_workcell::motion_sequence::MotionSequence

use tightpack_workcell::Pose;
use tightpack_workcell::motion_sequence::{ContactRule, MotionStep};
use tightpack_workcell::nalgebra::Translation3;

use crate::{PickMotion, TransitPlanner};

/// Speeds and forces of the picking and placing steps, with the defaults the nodes use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSpeeds {
    /// Free-space moves, m/s.
    pub transit: f64,
    /// Moves near objects and guarded descents, m/s.
    pub contact: f64,
    /// Contact force that ends a guarded descent, newtons.
    pub contact_force: f64,
    /// Time for the vacuum to build up or a released object to settle, seconds.
    pub settle: f64,
    /// Joint speed of transit motions, as a fraction of the velocity limits.
    pub joint_speed_scale: f64,
}

impl Default for StepSpeeds {
    fn default() -> Self {
        StepSpeeds {
            transit: 0.15,
            contact: 0.03,
            contact_force: 4.0,
            settle: 0.25,
            joint_speed_scale: 0.3,
        }
    }
}

/// The steps of a pick along `motion`, the approach a straight Cartesian move from the current
/// tool pose (for an arm already near the approach pose).
pub fn pick_steps(motion: &PickMotion, speeds: &StepSpeeds) -> Vec<MotionStep> {
    let mut steps = vec![MotionStep::move_to(
        "approach",
        vec![motion.approach],
        speeds.transit,
    )];
    steps.extend(contact_steps(motion, speeds));
    steps
}

/// The steps of a pick along `motion` from anywhere: straight up to `clear_height` (base z of
/// the tool) when the tool is below it (after a failed pick it sits low over the pile); a
/// joint-space move planned by `planner` to the approach pose raised to `clear_height`, where
/// the tool is clear of the bin walls; straight down to the approach pose (a short vertical
/// line at the pick's orientation); then the descent, vacuum, check and lift of [`pick_steps`].
pub fn planned_pick_steps(
    planner: &TransitPlanner,
    motion: &PickMotion,
    clear_height: f64,
    speeds: &StepSpeeds,
) -> Vec<MotionStep> {
    let planner = planner.clone();
    let above = over_pick_pose(motion, clear_height);
    let mut steps = vec![
        MotionStep::move_from_tool("clear", speeds.transit, move |tool| {
            let mut up = *tool;
            up.translation.vector.z = clear_height.max(tool.translation.vector.z);
            vec![up]
        }),
        MotionStep::move_joints("over pick", speeds.joint_speed_scale, move |joints| {
            planner.joint_path(joints, &above)
        }),
        MotionStep::move_to("approach", vec![motion.approach], speeds.transit),
    ];
    steps.extend(contact_steps(motion, speeds));
    steps
}

/// Where the joint-space move of [`planned_pick_steps`] ends: the approach pose raised to
/// `clear_height` (base z of the tool) when it is lower.
pub fn over_pick_pose(motion: &PickMotion, clear_height: f64) -> Pose {
    let mut above = motion.approach;
    above.translation.vector.z = clear_height.max(above.translation.vector.z);
    above
}

/// How far the cup is pressed on after the descent met the face, metres (along the tool's z).
const PRESS_DEPTH: f64 = 0.003;

/// Descent, press, vacuum on, settle, attachment check, lift.
fn contact_steps(motion: &PickMotion, speeds: &StepSpeeds) -> Vec<MotionStep> {
    let lift = *motion;
    vec![
        MotionStep::guarded(
            "descend",
            vec![motion.descend_to],
            speeds.contact,
            speeds.contact_force,
            ContactRule::Expect,
        ),
        // Press the compliant cup a little onto the face so that its lip sits flat before the
        // vacuum is switched on (the descent stops at the first touch of the lip).
        MotionStep::move_from_tool("press", speeds.contact, move |tool| {
            vec![tool * Translation3::new(0.0, 0.0, PRESS_DEPTH)]
        }),
        MotionStep::Vacuum(true),
        MotionStep::Dwell(speeds.settle),
        MotionStep::ExpectAttached(true),
        MotionStep::move_from_tool("lift", speeds.contact * 2.0, move |tool| {
            vec![lift.lift_from(tool)]
        })
        .holding(),
    ]
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use tightpack_workcell::nalgebra::{Point3, Translation3, Vector3};
    use tightpack_workcell::robot::{CartesianPathOptions, IkOptions, IkTarget, RobotModel};
    use tightpack_workcell::scene::Scene;
    use tightpack_workcell::{PickPoint, Pose};

    use super::*;
    use crate::{PickParams, tool_rotation_facing};

    /// Top-down tool poses over a 3 x 3 grid of the source bin's floor, `height` above it.
    fn over_source_floor(scene: &Scene, height: f64) -> Vec<Pose> {
        let bin = scene
            .bin(&scene.source_bin)
            .expect("the default scene has a source bin");
        let mut poses = Vec::new();
        for i in -1..=1 {
            for j in -1..=1 {
                let p = bin.base_from_bin * Point3::new(0.08 * i as f64, 0.1 * j as f64, height);
                poses.push(Pose::from_parts(
                    Translation3::from(p.coords),
                    tool_rotation_facing(&Vector3::z(), 0.5 * j as f64),
                ));
            }
        }
        poses
    }

    /// The regression behind `approach: motion rejected … out of reach`: after a failed pick the
    /// tool sits low over one part of the pile, and the next pick's approach pose, reachable on
    /// its own, was reached by a straight Cartesian line that the robot model refused. The
    /// planned steps reach every approach pose over the source bin from every such start: the
    /// joint-space move ends at the pose above the pick, and the line down from there to the
    /// approach pose is accepted.
    #[test]
    fn approaches_after_a_failed_pick_are_reached_in_joint_space() {
        let scene = Scene::default_embedded();
        let robot = Arc::new(RobotModel::iiwa14().expect("the compiled-in URDF"));
        let planner = TransitPlanner::new(robot.clone(), &scene);
        let bin = scene.bin(&scene.source_bin).expect("a source bin");
        let rim = bin.base_from_bin.translation.vector.z + bin.inner_size.z;
        let params = PickParams::default();
        let clear = rim + params.approach_distance;
        let home = scene.robot.home.clone();
        let ik = IkOptions::default();
        let (mut lines, mut rejected_lines) = (0, 0);
        for start_pose in over_source_floor(&scene, 0.06) {
            let start = robot
                .solve_ik(&IkTarget::Pose(start_pose), &home, &ik)
                .expect("a low tool pose over the pile is reachable")
                .joints;
            for goal in over_source_floor(&scene, 0.03) {
                let pick = PickPoint {
                    position: Point3::from(goal.translation.vector),
                    normal: Vector3::z(),
                    flat_radius: 0.02,
                    score: 1.0,
                };
                let yaw = {
                    let x = goal.rotation * Vector3::x();
                    x.y.atan2(x.x)
                };
                let motion = PickMotion::new(&pick, yaw, &params);
                lines += 1;
                if robot
                    .cartesian_path(&start, &motion.approach, &CartesianPathOptions::default())
                    .is_err()
                {
                    rejected_lines += 1;
                }
                let steps = planned_pick_steps(&planner, &motion, clear, &StepSpeeds::default());
                let Some(MotionStep::MoveJoints { path, label, .. }) = steps.get(1) else {
                    panic!("the second step is the joint-space move: {steps:?}");
                };
                assert_eq!(*label, "over pick");
                // The joint move starts where the `clear` step ends: straight above the start.
                let mut cleared = start_pose;
                cleared.translation.vector.z = clear;
                let from = robot
                    .solve_ik(&IkTarget::Pose(cleared), &start, &ik)
                    .expect("straight above the start is reachable")
                    .joints;
                let joints = path(&from).unwrap_or_else(|e| panic!("no joint path: {e}"));
                let end = joints.last().expect("a non-empty path");
                let reached = robot.base_from_tool(end).expect("FK");
                let above = motion.approach.translation.vector
                    + Vector3::z() * (clear - motion.approach.translation.vector.z);
                assert!(
                    (reached.translation.vector - above).norm() < 1e-3,
                    "the joint move ends above the pick: {:?} vs {above:?}",
                    reached.translation.vector
                );
                assert!(reached.rotation.angle_to(&motion.approach.rotation) < 1e-2);
                robot
                    .cartesian_path(end, &motion.approach, &CartesianPathOptions::default())
                    .unwrap_or_else(|e| panic!("the line down to the approach pose: {e}"));
            }
        }
        eprintln!("straight approach lines rejected: {rejected_lines}/{lines}");
        // The cause is real: some of these straight lines are refused by the robot model.
        assert!(rejected_lines > 0, "no straight approach line was rejected");
    }
}
