//! The robot model: URDF, kinematics, Cartesian paths, collisions, reachability, transit planning.
//!
//! # Frames
//! The base frame is the URDF root link (`iiwa_link_0`, at the origin of the workcell). Poses
//! are named `base_from_<frame>`. The tool frame `suction_cup` sits at the cup's lip with its z
//! axis pointing out of the cup, so a top-down tool pose has z pointing down.
//!
//! # Main items
//! - [`RobotModel`]: the chain from a URDF ([`RobotModel::iiwa14`] for the workcell's arm, the
//!   KUKA LBR iiwa 14 R820 with its suction tool), forward kinematics
//!   ([`RobotModel::base_from_tool`], [`RobotModel::base_from_link`]), the geometric
//!   [`RobotModel::jacobian`] and manipulability.
//! - IK: [`RobotModel::solve_ik`] for an [`IkTarget`] (a full pose, or top-down with free or
//!   windowed yaw), damped least squares with null-space joint-limit avoidance and restarts.
//! - Cartesian lines: [`RobotModel::cartesian_path`] gives a [`CartesianPath`] or a typed
//!   [`PathError`] (unreachable, singular, joint jump, too fast, colliding).
//! - [`ToolTube`]: the tube behind the cup, and whether it clears the walls.
//! - Collisions: [`ArmCollisionChecker`] against [`Obstacle`] boxes (parry3d; the nalgebra to
//!   glam conversion lives only in `parry_convert.rs`).
//! - [`ReachabilityMap`]: the top-down pick map over the table (the paper's IK study), and its
//!   picture ([`ReachabilityMap::render`]).
//! - Transit: [`plan_transit`] (RRT-Connect and shortcutting) and [`TransitCache`] (replay, JSON).
//! - Timing: [`JointTrajectory`] (trapezoidal rest-to-rest, or timed Cartesian samples).

mod arm_collision;
mod arm_line_check;
mod cartesian_path;
mod forward_kinematics;
mod inverse_kinematics;
mod joint_trajectory;
mod obstacle;
mod parry_convert;
mod path_error;
mod reachability_image;
mod reachability_map;
mod robot_model;
mod robot_model_error;
mod tool_tube;
mod transit_cache;
mod transit_planner;
mod urdf_loading;

pub use arm_collision::{
    ArmCollisionChecker, CollisionOptions, Contact, LinkCollision, PreparedCheck,
    SELF_COLLISION_LINK_GAP,
};
pub use arm_line_check::{
    ArmLineCheck, PLANNING_SPEED, TABLE_CLEARANCE, TOOL_BODY_LINK, WorkcellObstacles,
};
pub use cartesian_path::{CartesianPath, CartesianPathOptions};
pub use forward_kinematics::manipulability_of;
pub use inverse_kinematics::{
    IkError, IkOptions, IkSolution, IkTarget, YawWindow, tool_yaw, wrap_angle,
};
pub use joint_trajectory::{JointTrajectory, SegmentProfile, TimingOptions};
pub use obstacle::Obstacle;
pub use path_error::PathError;
pub use reachability_image::{ReachabilityOverlay, RgbImage, TableRectangle};
pub use reachability_map::{ReachabilityMap, ReachabilityOptions};
pub use robot_model::{
    ChainJoint, CollisionGeometry, IIWA14_URDF, JointKind, JointLimits, LinkCollisionShape,
    RobotModel,
};
pub use robot_model_error::RobotModelError;
pub use tool_tube::{TUBE_MARGIN, ToolTube};
pub use transit_cache::{TransitCache, TransitCacheError};
pub use transit_planner::{TransitError, TransitOptions, TransitPath, plan_transit};
