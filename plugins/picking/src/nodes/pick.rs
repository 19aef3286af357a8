//! `Pick`: approach, descend along the face normal until contact, vacuum on, verify, lift.

use std::sync::Arc;

use tightpack_bt::{
    BuildError, Input, NodeError, NodeSpec, Output, Port, PortBinder, PortDirection,
    StatefulAction, Status, TickContext,
};
use tightpack_workcell::motion_sequence::MotionSequence;
use tightpack_workcell::nalgebra::Vector3;
use tightpack_workcell::robot::{ArmLineCheck, IkOptions, IkTarget, ToolTube, WorkcellObstacles};
use tightpack_workcell::{Face, ObjectEstimate, PickPoint, Pose};

use super::workcell_access::{
    arm_joints, count, model, object_type, object_yaw, optional, pick_point_type, pose_type,
    robot_model, tool_pose, workcell, yaw_of,
};
use crate::{
    PickMotion, PickParams, StepSpeeds, TransitPlanner, lip_room_along, over_pick_pose,
    planned_pick_steps, side_face_pick_points, workable_pick_motion,
};

/// Whether the arm reaches the pose above the pick and runs the approach, the descent and
/// the lift of `motion` from there clear of the workcell's bins.
fn whole_pick_is_clear(
    check: &ArmLineCheck,
    joints: &[f64],
    motion: &PickMotion,
    above: &Pose,
) -> bool {
    let ik = IkOptions {
        preferred_posture: Some(joints.to_vec()),
        ..IkOptions::default()
    };
    check
        .robot()
        .solve_ik(&IkTarget::Pose(*above), joints, &ik)
        .is_ok_and(|s| {
            check
                .line_through(
                    &s.joints,
                    &[motion.approach, motion.descend_to, motion.lift],
                )
                .is_ok()
        })
}

/// The largest cup tilt from a face's normal, as a fraction of the seal's angle tolerance: the
/// lip lands on one edge first and must still seal when pressed on.
const TILT_OF_TOLERANCE: f64 = 2.0 / 3.0;

/// Picks an object at a pick point with the suction cup.
///
/// The arm first rises above the highest bin rim by `approach_distance` when it is lower (it
/// sits over the pile after a failed pick), then reaches the approach pose by a joint-space
/// move (IK near the current joints, the transit planner around the bins), and only the
/// descent along the normal and the lift are straight Cartesian lines.
///
/// The cup goes square to the face unless its tube would land on a bin wall there, or the arm
/// cannot reach the pose above the pick: then it is tilted from the normal by up to
/// `max_tilt_deg` (and two thirds of the cup's angle tolerance), at the pick point or with the
/// lip moved the way it leans as far as the face leaves room, the first such motion that
/// clears the walls and is reachable ([`workable_pick_motion`](crate::workable_pick_motion)).
///
/// With `side_faces_deg` above 0 and no such motion, the other faces of `object` tilted at
/// most that far from level are tried the same way, nearest level first
/// ([`side_face_pick_points`](crate::side_face_pick_points)), each motion also checked from
/// above the pick to the lift against the bins: a bar standing on its end and leaning on the
/// wall nearest the robot is then taken by its large face, the tool tilted (beyond the
/// paper's top-down picks). `object_from_tool` says which face the cup holds.
///
/// - **Success**: the cup holds the object, lifted; `object_from_tool` is its offset under the
///   cup (when `object` was given).
/// - **Failure**: `reason` is `no_contact` (nothing under the cup), `not_attached` (no seal),
///   `lost_object` (dropped while lifting), `rejected` (the robot model refused a motion) or
///   `hardware`; the counters record a failed pick.
/// - **Running**: while the arm moves.
///
/// # Halting
/// Stops the arm where it is (the vacuum stays as it was).
///
/// ```yaml
/// - Pick: { pick_point: "{pick}", object: "{object}", object_from_tool: "{held_offset}", reason: "{why}" }
/// ```
pub struct Pick {
    pick_point: Input<PickPoint>,
    object: Input<ObjectEstimate>,
    approach_distance: Input<f64>,
    overtravel: Input<f64>,
    lift_height: Input<f64>,
    contact_force: Input<f64>,
    max_tilt_deg: Input<f64>,
    side_faces_deg: Input<f64>,
    object_from_tool: Output<Pose>,
    reason: Output<String>,
    detail: Output<String>,
    /// The transit planner, the tool's tube and the arm's line check, from the scene's robot
    /// model, read once.
    planner: Option<(TransitPlanner, Option<ToolTube>, ArmLineCheck)>,
    run: Option<(MotionSequence, Option<ObjectEstimate>)>,
}

impl NodeSpec for Pick {
    const NAME: &'static str = "Pick";
    const DESCRIPTION: &'static str =
        "Picks at a pick point: approach, guarded descent along the normal, vacuum, check, lift";
    fn ports() -> Vec<Port> {
        vec![
            Port::new("pick_point", PortDirection::In, pick_point_type())
                .description("where the cup goes, with the surface normal"),
            Port::new("object", PortDirection::In, object_type())
                .optional()
                .description("the object's estimate: aligns the cup and gives `object_from_tool`"),
            Port::input::<f64>("approach_distance")
                .default_value("0.06")
                .description("start of the descent above the surface along the normal, m"),
            Port::input::<f64>("overtravel")
                .default_value("0.015")
                .description("how far past the surface the guarded descent may go, m"),
            Port::input::<f64>("lift_height")
                .default_value("0.12")
                .description("lift after the seal holds, m"),
            Port::input::<f64>("contact_force")
                .default_value("4.0")
                .description("force that ends the descent, N"),
            Port::input::<f64>("max_tilt_deg")
                .default_value("10")
                .description(
                    "largest tilt of the cup from the face normal where square fails, deg",
                ),
            Port::input::<f64>("side_faces_deg")
                .default_value("0")
                .description(
                    "where the arm can take the pick point by no motion, the other faces of `object` tilted at most this far from level are tried, nearest level first (0: none; beyond the paper's top-down picks), deg",
                ),
            Port::new("object_from_tool", PortDirection::Out, pose_type())
                .optional()
                .description("the held object's offset under the cup"),
            Port::output::<String>("reason").description("why the pick failed (a failure kind)"),
            Port::output::<String>("detail").description("the failure in a sentence"),
        ]
    }
    fn build(ports: &mut PortBinder<'_>) -> Result<Self, BuildError> {
        Ok(Pick {
            pick_point: ports.input_opaque("pick_point")?,
            object: ports.input_opaque("object")?,
            approach_distance: ports.input("approach_distance")?,
            overtravel: ports.input("overtravel")?,
            lift_height: ports.input("lift_height")?,
            contact_force: ports.input("contact_force")?,
            max_tilt_deg: ports.input("max_tilt_deg")?,
            side_faces_deg: ports.input("side_faces_deg")?,
            object_from_tool: ports.output("object_from_tool")?,
            reason: ports.output("reason")?,
            detail: ports.output("detail")?,
            planner: None,
            run: None,
        })
    }
}

impl StatefulAction for Pick {
    fn on_start(&mut self, ctx: &mut TickContext<'_>) -> Result<Status, NodeError> {
        let workcell = workcell(ctx)?;
        let pick = self.pick_point.get(ctx)?;
        let object = optional(ctx, &self.object)?;
        // The object's model and estimated pose: the cup's yaw, and the face the lip must
        // stay on if the pick point moves.
        let face_model = match &object {
            Some(o) => Some((model(workcell, Some(o.model.clone()))?, o.base_from_object)),
            None => None,
        };
        let yaw = match &face_model {
            Some((m, pose)) => object_yaw(m, pose),
            None => yaw_of(&tool_pose(workcell)?),
        };
        let params = PickParams {
            approach_distance: self.approach_distance.get(ctx)?,
            overtravel: self.overtravel.get(ctx)?,
            lift_height: self.lift_height.get(ctx)?,
        };
        let speeds = StepSpeeds {
            transit: workcell.scene.robot.cartesian_speed,
            contact_force: self.contact_force.get(ctx)?,
            ..StepSpeeds::default()
        };
        if self.planner.is_none() {
            // Read once: the robot model of the scene's URDF.
            let robot = Arc::new(robot_model(workcell)?);
            let tube = ToolTube::of_robot(&robot);
            let planner = TransitPlanner::new(robot.clone(), &workcell.scene);
            let check = ArmLineCheck::new(robot, WorkcellObstacles::of_scene(&workcell.scene));
            self.planner = Some((planner, tube, check));
        }
        let Some((planner, tube, check)) = self.planner.as_ref() else {
            return Ok(Status::Failure);
        };
        let rim = workcell
            .scene
            .bins
            .iter()
            .map(|b| b.base_from_bin.translation.vector.z + b.inner_size.z)
            .fold(f64::NEG_INFINITY, f64::max);
        let clear_height = rim + params.approach_distance;
        let max_tilt = self
            .max_tilt_deg
            .get(ctx)?
            .to_radians()
            .min(TILT_OF_TOLERANCE * workcell.scene.suction.angle_tolerance)
            .max(0.0);
        let joints = arm_joints(workcell)?;
        let cup_radius = workcell.scene.suction.cup_radius;
        let seen_room = (pick.flat_radius - cup_radius).max(0.0);
        // The lip may move as far as the flat patch seen around it, or the estimated face.
        let room_along = |d: &Vector3<f64>| {
            face_model.as_ref().map_or(seen_room, |(m, pose)| {
                lip_room_along(&pick, m, pose, cup_radius, d).max(seen_room)
            })
        };
        let workable = |m: &PickMotion| {
            tube.is_none_or(|t| t.is_clear_of(&m.contact, planner.obstacles()))
                && planner.reaches(&joints, &over_pick_pose(m, clear_height))
        };
        let side_faces = self.side_faces_deg.get(ctx)?.to_radians();
        let motion = workable_pick_motion(&pick, yaw, &params, max_tilt, room_along, workable)
            .or_else(|| {
                // Out of reach at the point: another face of the estimate, tilted at most
                // `side_faces` (a bar on its end leaning on the wall nearest the robot).
                let (object_model, pose) = face_model.as_ref().filter(|_| side_faces > 0.0)?;
                let picked = Face::facing(&(pose.rotation.inverse() * pick.normal));
                // With the tool tilted far, the wrist swings low beside the bin: the whole
                // motion from above the pick to the lift must clear the walls too.
                let clear_all_along = |motion: &PickMotion| {
                    let above = over_pick_pose(motion, clear_height);
                    workable(motion) && whole_pick_is_clear(check, &joints, motion, &above)
                };
                side_face_pick_points(object_model, pose, picked, side_faces)
                    .into_iter()
                    .find_map(|side| {
                        let room = |d: &Vector3<f64>| {
                            lip_room_along(&side, object_model, pose, cup_radius, d)
                        };
                        workable_pick_motion(&side, yaw, &params, max_tilt, room, clear_all_along)
                    })
            })
            .unwrap_or_else(|| PickMotion::new(&pick, yaw, &params));
        count(workcell, |c| c.picks += 1);
        let steps = planned_pick_steps(planner, &motion, clear_height, &speeds);
        self.run = Some((MotionSequence::new(steps), object));
        self.on_running(ctx)
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_>) -> Result<Status, NodeError> {
        let Some((sequence, object)) = self.run.as_mut() else {
            return Ok(Status::Failure);
        };
        let status = sequence.tick(ctx, &self.reason, &self.detail)?;
        match status {
            Status::Success => {
                if let (Some(o), Some(contact)) = (object.as_ref(), sequence.end_of("descend")) {
                    self.object_from_tool
                        .set(ctx, o.base_from_object.inverse() * contact)?;
                }
            }
            Status::Failure => {
                let workcell = workcell(ctx)?;
                count(workcell, |c| c.failed_picks += 1);
            }
            _ => {}
        }
        Ok(status)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_>) {
        if let Some((sequence, _)) = self.run.as_mut() {
            sequence.halt_in(ctx);
        }
    }
}
