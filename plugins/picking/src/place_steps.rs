//! The steps after a pick: transit to above the target bin with the object held, lowering to
//! a release pose and letting go, or (the V5 baseline) dropping from above.

use tightpack_workcell::Pose;
use tightpack_workcell::motion_sequence::{ContactRule, MotionStep};
use tightpack_workcell::nalgebra::Translation3;

use crate::{StepSpeeds, TransitPlanner};

/// Transit with the object held: straight up to `transit_height` (base z of the tool), the
/// planned joint-space transit to above `above` at that height, then straight down to `above`.
pub fn transfer_steps(
    planner: &TransitPlanner,
    above: &Pose,
    transit_height: f64,
    speeds: &StepSpeeds,
) -> Vec<MotionStep> {
    let mut over = *above;
    over.translation.vector.z = transit_height.max(above.translation.vector.z);
    let planner = planner.clone();
    vec![
        MotionStep::move_from_tool("lift to transit", speeds.transit, move |tool| {
            let mut up = *tool;
            up.translation.vector.z = transit_height.max(tool.translation.vector.z);
            vec![up]
        })
        .holding(),
        MotionStep::move_joints("transit", speeds.joint_speed_scale, move |joints| {
            planner.joint_path(joints, &over)
        })
        .holding(),
        MotionStep::move_to("over target", vec![*above], speeds.transit).holding(),
    ]
}

/// Lowering the held object to `release` (a guarded move: touching a neighbour ends it early),
/// vacuum off, a pause for the object to settle, the check that it is gone, and a retreat of
/// `retreat_height` straight up.
pub fn release_steps(release: &Pose, retreat_height: f64, speeds: &StepSpeeds) -> Vec<MotionStep> {
    vec![
        MotionStep::Move {
            label: "lower",
            waypoints: tightpack_workcell::motion_sequence::Waypoints::Fixed(vec![*release]),
            speed: speeds.contact,
            guard: Some(tightpack_workcell::hardware::ForceGuard {
                max_force: speeds.contact_force,
            }),
            contact: ContactRule::Allow,
            holding: true,
        },
        MotionStep::Vacuum(false),
        MotionStep::Dwell(speeds.settle),
        MotionStep::ExpectAttached(false),
        retreat_step(retreat_height, speeds),
    ]
}

/// The V5 baseline's drop: down to `drop` with the object held, vacuum off, a pause while it
/// falls, and the retreat. The way down is guarded: when the hanging object meets something
/// (an object dropped earlier on this target) it is let go there, as a drop from above does,
/// instead of being pressed on until the arm's protective stop leaves it on the cup.
pub fn drop_steps(drop: &Pose, retreat_height: f64, speeds: &StepSpeeds) -> Vec<MotionStep> {
    vec![
        MotionStep::guarded(
            "drop",
            vec![*drop],
            speeds.contact,
            speeds.contact_force,
            ContactRule::Allow,
        )
        .holding(),
        MotionStep::Vacuum(false),
        MotionStep::Dwell(2.0 * speeds.settle),
        MotionStep::ExpectAttached(false),
        retreat_step(retreat_height, speeds),
    ]
}

/// Straight up by `height` from wherever the tool is.
pub fn retreat_step(height: f64, speeds: &StepSpeeds) -> MotionStep {
    MotionStep::move_from_tool("retreat", speeds.transit, move |tool| {
        vec![Translation3::new(0.0, 0.0, height) * tool]
    })
}
