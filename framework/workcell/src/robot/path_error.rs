//! Why a Cartesian path or a joint-space motion cannot be executed.

use thiserror::Error;

use super::{LinkCollision, RobotModelError};

/// The reason a Cartesian straight-line path was rejected. `at` is the fraction of the path
/// (0 at the start pose, 1 at the goal) where the problem appears.
#[derive(Debug, Error)]
pub enum PathError {
    /// IK found no configuration near the previous waypoint's.
    #[error("the tool pose at {:.0}% of the path is out of reach ({:.1} mm, {:.2}° off)", .at * 100.0, .position_error * 1e3, .orientation_error.to_degrees())]
    Unreachable {
        /// Fraction of the path.
        at: f64,
        /// Remaining position error of the best IK attempt, metres.
        position_error: f64,
        /// Remaining orientation error, radians.
        orientation_error: f64,
    },
    /// Manipulability fell below the threshold: the arm is at or near a singularity.
    #[error("singularity at {:.0}% of the path: manipulability {manipulability:.2e} below {threshold:.2e}", .at * 100.0)]
    Singularity {
        /// Fraction of the path.
        at: f64,
        /// Yoshikawa manipulability there (or at the last reachable sample before it, when IK
        /// stalled at the singularity).
        manipulability: f64,
        /// The threshold it fell below.
        threshold: f64,
    },
    /// IK found no configuration near the previous sample's, which has a joint pinned at its
    /// limit: the line needs that joint beyond it (a folded elbow, a wrist bent all the way).
    #[error("joint `{joint}` is at its limit ({:.1}°) at {:.0}% of the path", .limit.to_degrees(), .at * 100.0)]
    JointLimit {
        /// Fraction of the path.
        at: f64,
        /// The joint.
        joint: String,
        /// The limit it is pinned at, radians.
        limit: f64,
    },
    /// Consecutive waypoints' IK solutions differ by more than allowed: the solution switched
    /// branch (an IK discontinuity).
    #[error("joint `{joint}` jumps by {:.1}° at {:.0}% of the path (at most {:.1}° per step)", .jump.to_degrees(), .at * 100.0, .max_jump.to_degrees())]
    JointJump {
        /// Fraction of the path.
        at: f64,
        /// The joint that jumps.
        joint: String,
        /// The jump, radians.
        jump: f64,
        /// The allowed jump per waypoint step, radians.
        max_jump: f64,
    },
    /// Following the line at the commanded tool speed needs a joint faster than its limit.
    #[error("joint `{joint}` would need {:.0}°/s at {:.0}% of the path (limit {:.0}°/s)", .required.to_degrees(), .at * 100.0, .limit.to_degrees())]
    JointVelocityLimit {
        /// Fraction of the path.
        at: f64,
        /// The joint.
        joint: String,
        /// The speed the path needs, rad/s.
        required: f64,
        /// The joint's limit (scaled by the path's velocity scale), rad/s.
        limit: f64,
    },
    /// A link comes too close to an obstacle, or hits another link.
    #[error("{collision} at {:.0}% of the path", .at * 100.0)]
    Collision {
        /// Fraction of the path.
        at: f64,
        /// Which link hits what.
        collision: LinkCollision,
    },
    /// The start configuration or an option is malformed (wrong joint count, unknown link).
    #[error(transparent)]
    Model(#[from] RobotModelError),
}

impl PathError {
    /// The fraction of the path where the problem appears (`None` for a malformed request).
    pub fn at(&self) -> Option<f64> {
        match self {
            PathError::Unreachable { at, .. }
            | PathError::Singularity { at, .. }
            | PathError::JointLimit { at, .. }
            | PathError::JointJump { at, .. }
            | PathError::JointVelocityLimit { at, .. }
            | PathError::Collision { at, .. } => Some(*at),
            PathError::Model(_) => None,
        }
    }
}
