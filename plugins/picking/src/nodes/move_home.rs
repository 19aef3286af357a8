//! `MoveHome`: the arm back to its home configuration, out of the cameras' view.

use std::sync::Arc;

use tightpack_bt::{
    BuildError, Input, NodeError, NodeSpec, Output, Port, PortBinder, StatefulAction, Status,
    TickContext,
};
use tightpack_workcell::motion_sequence::{MotionSequence, MotionStep};

use super::workcell_access::{arm_joints, robot_model, tool_pose, workcell};
use crate::{StepSpeeds, TransitPlanner};

/// Moves the arm to the scene's home configuration: straight up to `clearance` above the
/// highest bin rim when the tool is lower (less high when the robot model finds that line
/// singular or out of reach), then a planned joint-space move (the transit planner around the
/// bins). Sensing needs it: after a failed pick, a drop back into the pile or a
/// topple the arm hangs over the source bin and hides the pile from the camera above it, and
/// after a release it hides the packed bin; sensing again from there sees the same occluded
/// frame every time.
///
/// - **Success**: the arm is at home (at once when it already is).
/// - **Failure**: `reason` is `rejected` (no path) or `hardware`; `detail` says more.
/// - **Running**: while the arm moves.
///
/// # Halting
/// Stops the arm.
///
/// ```yaml
/// - MoveHome: { reason: "{reason}" }
/// ```
pub struct MoveHome {
    clearance: Input<f64>,
    reason: Output<String>,
    detail: Output<String>,
    planner: Option<TransitPlanner>,
    sequence: Option<MotionSequence>,
}

impl NodeSpec for MoveHome {
    const NAME: &'static str = "MoveHome";
    const DESCRIPTION: &'static str =
        "Moves the arm to its home configuration, out of the cameras' view (up, then joint move)";
    fn ports() -> Vec<Port> {
        vec![
            Port::input::<f64>("clearance")
                .default_value("0.06")
                .description("height above the highest bin rim the tool rises to first, m"),
            Port::output::<String>("reason").description("why the move failed (a failure kind)"),
            Port::output::<String>("detail").description("the failure in a sentence"),
        ]
    }
    fn build(ports: &mut PortBinder<'_>) -> Result<Self, BuildError> {
        Ok(MoveHome {
            clearance: ports.input("clearance")?,
            reason: ports.output("reason")?,
            detail: ports.output("detail")?,
            planner: None,
            sequence: None,
        })
    }
}

/// Joints closer than this (radians, each) to home count as home.
const AT_HOME: f64 = 1e-3;

impl StatefulAction for MoveHome {
    fn on_start(&mut self, ctx: &mut TickContext<'_>) -> Result<Status, NodeError> {
        let workcell = workcell(ctx)?;
        let home = workcell.scene.robot.home.clone();
        let joints = arm_joints(workcell)?;
        if joints.len() == home.len()
            && joints
                .iter()
                .zip(&home)
                .all(|(q, h)| (q - h).abs() <= AT_HOME)
        {
            return Ok(Status::Success);
        }
        if self.planner.is_none() {
            // Read once: the robot model of the scene's URDF.
            let robot = robot_model(workcell)?;
            self.planner = Some(TransitPlanner::new(Arc::new(robot), &workcell.scene));
        }
        let Some(planner) = self.planner.clone() else {
            return Ok(Status::Failure);
        };
        let rim = workcell
            .scene
            .bins
            .iter()
            .map(|b| b.base_from_bin.translation.vector.z + b.inner_size.z)
            .fold(f64::NEG_INFINITY, f64::max);
        let clear_height = rim + self.clearance.get(ctx)?;
        let speeds = StepSpeeds {
            transit: workcell.scene.robot.cartesian_speed,
            ..StepSpeeds::default()
        };
        let tool = tool_pose(workcell)?;
        let mut steps = Vec::new();
        if tool.translation.vector.z < clear_height {
            // Straight up to the clear height; near the edge of the reach that line can run
            // into a wrist or elbow singularity, so lower heights are tried (down to the rim,
            // then a short lift off whatever the tool rests on), and with none the joint-space
            // move starts from where the tool is.
            let z = tool.translation.vector.z;
            let rise = [
                clear_height,
                rim + 0.5 * (clear_height - rim),
                rim + 0.01,
                z + 0.03,
            ]
            .into_iter()
            .filter(|&up| up > z)
            .find(|&up| {
                let mut lifted = tool;
                lifted.translation.vector.z = up;
                planner.cartesian_line_ok(&joints, &lifted)
            });
            if let Some(z) = rise {
                steps.push(MotionStep::move_from_tool(
                    "clear",
                    speeds.transit,
                    move |tool| {
                        let mut up = *tool;
                        up.translation.vector.z = z;
                        vec![up]
                    },
                ));
            }
        }
        steps.push(MotionStep::move_joints(
            "home",
            speeds.joint_speed_scale,
            move |joints| planner.joint_path_to(joints, &home),
        ));
        self.sequence = Some(MotionSequence::new(steps));
        self.on_running(ctx)
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_>) -> Result<Status, NodeError> {
        match self.sequence.as_mut() {
            Some(sequence) => sequence.tick(ctx, &self.reason, &self.detail),
            None => Ok(Status::Failure),
        }
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_>) {
        if let Some(sequence) = self.sequence.as_mut() {
            sequence.halt_in(ctx);
        }
    }
}
