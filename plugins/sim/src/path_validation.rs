//! The robot model's verdict on a commanded motion, and the trajectory that realises it.
//!
//! The simulated arm refuses what the real one would, using the workcell's robot model
//! (`tightpack_workcell::robot`): a Cartesian segment is planned by
//! [`RobotModel::cartesian_path`] (IK at every sample seeded by the previous one, joint limits,
//! singularities, no jump between branches) and checked for arm-link collisions with the bins
//! and the table; a joint path must stay within the limits and clear of the same obstacles.
//!
//! A Cartesian line runs at the commanded tool speed except where a joint would exceed its
//! velocity limit: there the tool slows down (as MoveIt's time parametrisation of a Cartesian
//! path does, which the paper's workcell used), rather than the motion being refused. A refusal is [`MotionError::Rejected`] naming the segment and the
//! reason, before anything moves.
//!
//! The tool itself (`suction_tool`, the tube and cup) is left out of the robot model's check:
//! it is simulated as a compliant body that meets objects and walls in the physics world.

use std::sync::Arc;

use tightpack_workcell::Pose;
use tightpack_workcell::hardware::MotionError;
use tightpack_workcell::robot::{
    ArmLineCheck, CartesianPathOptions, JointTrajectory, PLANNING_SPEED, RobotModel,
    TOOL_BODY_LINK, TimingOptions, WorkcellObstacles,
};
use tightpack_workcell::scene::Scene;

use crate::tool_trajectory::{ToolTrajectory, TrajectorySample};

/// The link of the tool, simulated as a body rather than checked as an obstacle.
pub const TOOL_LINK: &str = TOOL_BODY_LINK;
/// Tool speed (m/s and rad/s) at which Cartesian lines are handed to the robot model, so that
/// its joint-velocity check never refuses them: this validator re-times them itself.
pub const PLANNING_CRAWL: f64 = PLANNING_SPEED;
/// Sampling period of joint-space motions, seconds.
pub const JOINT_SAMPLE_PERIOD: f64 = 0.01;
/// Joint acceleration of joint-space motions, rad/s².
pub const JOINT_ACCELERATION: f64 = 2.0;

/// Plans and checks the simulated arm's motions.
pub struct PathValidator {
    check: ArmLineCheck,
}

impl PathValidator {
    /// A validator for `robot` in `scene`: the obstacles are the bins (at rest) and the table.
    pub fn new(robot: Arc<RobotModel>, scene: &Scene) -> PathValidator {
        PathValidator {
            check: ArmLineCheck::new(robot, WorkcellObstacles::of_scene(scene)),
        }
    }

    /// The robot model.
    pub fn robot(&self) -> &RobotModel {
        self.check.robot()
    }

    /// Plans a straight-line Cartesian motion from `start_joints` through `waypoints` at
    /// `speed` m/s.
    pub fn plan_cartesian(
        &self,
        start_joints: &[f64],
        waypoints: &[Pose],
        speed: f64,
    ) -> Result<ToolTrajectory, MotionError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(MotionError::Rejected(format!(
                "Cartesian speed must be a positive number of m/s, got {speed}"
            )));
        }
        if waypoints.is_empty() {
            return Err(MotionError::Rejected(
                "a Cartesian motion needs a waypoint".into(),
            ));
        }
        if let Some(k) = waypoints.iter().position(|p| !is_finite_pose(p)) {
            return Err(MotionError::Rejected(format!(
                "waypoint {k} is not a finite pose"
            )));
        }
        // The robot model checks reach, singularities and continuity; the timing is ours. It
        // is planned at a crawl so that its joint-velocity check never fires, and re-timed
        // below as MoveIt's time parametrisation does: the commanded tool speed, slowed only
        // where a joint would exceed its velocity limit.
        let options = CartesianPathOptions {
            tool_speed: PLANNING_CRAWL,
            tool_angular_speed: PLANNING_CRAWL,
            ..CartesianPathOptions::default()
        };
        let angular_speed = CartesianPathOptions::default().tool_angular_speed;
        let limits = self.check.robot().limits();
        let mut samples = vec![self.sample_at(0.0, start_joints.to_vec())?];
        for (k, waypoint) in waypoints.iter().enumerate() {
            let q0 = samples
                .last()
                .map(|s| s.joints.clone())
                .unwrap_or_else(|| start_joints.to_vec());
            let path = self
                .check
                .segment(&q0, waypoint, &options)
                .map_err(|e| MotionError::Rejected(format!("segment to waypoint {k}: {e}")))?;
            for (pose, q) in path.tool_poses.iter().zip(&path.joints).skip(1) {
                let Some(previous) = samples.last() else {
                    break;
                };
                let p = &previous.base_from_tool;
                let linear = (pose.translation.vector - p.translation.vector).norm() / speed;
                let angular = p.rotation.angle_to(&pose.rotation) / angular_speed;
                let joint = previous
                    .joints
                    .iter()
                    .zip(q)
                    .zip(limits)
                    .map(|((a, b), l)| (b - a).abs() / l.velocity)
                    .fold(0.0, f64::max);
                let time = previous.time + linear.max(angular).max(joint);
                samples.push(TrajectorySample {
                    time,
                    base_from_tool: *pose,
                    joints: q.clone(),
                });
            }
        }
        ToolTrajectory::new(samples)
            .ok_or_else(|| MotionError::Rejected("the path has no samples".into()))
    }

    /// Plans a joint-space motion from `start_joints` through `path`, rest to rest on each
    /// segment, at `speed_scale` of the joints' velocity limits.
    pub fn plan_joints(
        &self,
        start_joints: &[f64],
        path: &[Vec<f64>],
        speed_scale: f64,
    ) -> Result<ToolTrajectory, MotionError> {
        if !(speed_scale.is_finite() && speed_scale > 0.0 && speed_scale <= 1.0) {
            return Err(MotionError::Rejected(format!(
                "joint speed scale must be in (0, 1], got {speed_scale}"
            )));
        }
        let limits = self.check.robot().limits();
        for (k, q) in path.iter().enumerate() {
            if q.len() != self.check.robot().dof() {
                return Err(MotionError::Rejected(format!(
                    "joint path point {k} has {} values, the arm has {} joints",
                    q.len(),
                    self.check.robot().dof()
                )));
            }
            if let Some((j, (v, l))) = q
                .iter()
                .zip(limits)
                .enumerate()
                .find(|(_, (v, l))| !(v.is_finite() && l.contains(**v)))
            {
                return Err(MotionError::Rejected(format!(
                    "joint path point {k}: joint {} = {v:.3} rad is outside its limits \
                     [{:.3}, {:.3}]",
                    j + 1,
                    l.lower,
                    l.upper
                )));
            }
        }
        let mut waypoints = vec![start_joints.to_vec()];
        waypoints.extend(path.iter().cloned());
        let timing = TimingOptions {
            velocity_scale: speed_scale,
            acceleration: JOINT_ACCELERATION,
        };
        let trajectory = JointTrajectory::trapezoidal(waypoints, limits, &timing);
        let duration = trajectory.duration();
        let n = ((duration / JOINT_SAMPLE_PERIOD).ceil() as usize).max(1);
        let prepared = self
            .check
            .checker()
            .prepare(self.check.collision_options())
            .map_err(|e| MotionError::Rejected(e.to_string()))?;
        let mut samples = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let t = duration * i as f64 / n as f64;
            let q = trajectory.sample(t);
            let hit = prepared
                .first_collision(&q, self.check.obstacles().obstacles())
                .map_err(|e| MotionError::Rejected(e.to_string()))?;
            if let Some(hit) = hit {
                return Err(MotionError::Rejected(format!(
                    "joint motion: {} at {:.0}% of the motion",
                    self.check.obstacles().describe(&hit),
                    100.0 * t / duration.max(1e-12)
                )));
            }
            samples.push(self.sample_at(t, q)?);
        }
        ToolTrajectory::new(samples)
            .ok_or_else(|| MotionError::Rejected("the path has no samples".into()))
    }

    fn sample_at(&self, time: f64, joints: Vec<f64>) -> Result<TrajectorySample, MotionError> {
        let base_from_tool = self
            .check
            .robot()
            .base_from_tool(&joints)
            .map_err(|e| MotionError::Rejected(e.to_string()))?;
        Ok(TrajectorySample {
            time,
            base_from_tool,
            joints,
        })
    }
}

fn is_finite_pose(p: &Pose) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite())
        && p.rotation.coords.iter().all(|v| v.is_finite())
}
